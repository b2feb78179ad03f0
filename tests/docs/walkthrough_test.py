#!/usr/bin/env python3
"""Runs every command of the README's walkthrough, in order, as a newcomer would paste them.

Run: walkthrough_test.py SOURCE_DIR LANTERNE_BINARY (label gl: it renders). The commands
run in a scratch folder that holds `build/lanterne` (the binary under test) and the
repository's `content/` and `configs/`, so `my/` is made there and not in the tree.

Commands are run as written, with one change: `play` gets `--seconds 2 --screenshots 1`
so that it ends and leaves its first frame to look at. Beyond every command exiting 0,
the test checks what the walkthrough promises: the player and the captures show a lit
model (not a black frame), the regression step's last capture does find the change, and
the error against the reference is small.
"""
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import zlib

# A frame "shows something" when at least this share of its pixels has a channel above
# LIT_LEVEL of 255: the walkthrough's spider and floor cover about 60% of its frames, a
# black frame (the far plane clipping the model, no light reaching it) has none.
LIT_LEVEL = 24
MIN_LIT_SHARE = 0.25
# The walkthrough's scene scores about 58 dB against the reference in the tutorial tier;
# 40 dB is the quality floor the project asks of every tier.
MIN_PSNR_DB = 40.0


def read_png(path):
    """(width, height, channels, rows of bytes) of an 8-bit, non-interlaced PNG."""
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    position, chunks, header = 8, [], None
    while position < len(data):
        length = int.from_bytes(data[position:position + 4], "big")
        kind = data[position + 4:position + 8]
        body = data[position + 8:position + 8 + length]
        if kind == b"IHDR":
            header = body
        elif kind == b"IDAT":
            chunks.append(body)
        position += 12 + length
    width, height = int.from_bytes(header[0:4], "big"), int.from_bytes(header[4:8], "big")
    depth, color_type, interlace = header[8], header[9], header[12]
    assert depth == 8 and interlace == 0, f"{path}: only 8-bit non-interlaced PNGs are read"
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[color_type]
    raw = zlib.decompress(b"".join(chunks))
    stride, rows, previous = width * channels, [], bytearray(width * channels)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            left = line[x - channels] if x >= channels else 0
            up = previous[x]
            corner = previous[x - channels] if x >= channels else 0
            if kind == 1:
                line[x] = (line[x] + left) & 255
            elif kind == 2:
                line[x] = (line[x] + up) & 255
            elif kind == 3:
                line[x] = (line[x] + (left + up) // 2) & 255
            elif kind == 4:
                estimate = left + up - corner
                pa, pb, pc = abs(estimate - left), abs(estimate - up), abs(estimate - corner)
                line[x] = (line[x] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
        rows.append(line)
        previous = line
    return width, height, channels, rows


def lit_share(path):
    width, height, channels, rows = read_png(path)
    colour = min(channels, 3)
    lit = sum(
        1 for row in rows for x in range(width)
        if max(row[x * channels:x * channels + colour]) > LIT_LEVEL)
    return lit / (width * height)


def walkthrough_commands(readme):
    section = readme[readme.index("## Walkthrough"):]
    section = section[:section.index("\n## ", 1)]
    blocks = re.findall(r"```sh\n(.*?)```", section, re.S)
    assert blocks, "README.md: the walkthrough has no sh blocks"
    return "\n".join(blocks)


def main(source, binary):
    script = walkthrough_commands((source / "README.md").read_text())
    plays = re.findall(r"^build/lanterne play .*$", script, re.M)
    assert plays, "the walkthrough never plays a scene"
    script = re.sub(r"^(build/lanterne play .*)$", r"\1 --seconds 2 --screenshots 1", script, flags=re.M)
    failures = []
    with tempfile.TemporaryDirectory(prefix="walkthrough-") as scratch:
        root = pathlib.Path(scratch)
        (root / "build").mkdir()
        os.symlink(binary, root / "build" / "lanterne")
        for folder in ("content", "configs"):
            os.symlink(source / folder, root / folder)
        run = subprocess.run(["bash", "-e", "-x", "-c", script], cwd=root, capture_output=True,
                             text=True, timeout=600)
        log = run.stdout + run.stderr
        if run.returncode != 0:
            print(log[-6000:])
            return [f"the walkthrough's commands failed with exit {run.returncode}"]
        screenshots = sorted(root.glob("screenshot-*.png"))
        if len(screenshots) != len(plays):
            failures.append(f"{len(plays)} plays left {len(screenshots)} screenshots")
        frames = screenshots + sorted((root / "my").glob("*/frame_*.png"))
        frames = [f for f in frames if "diff" not in f.parts and not f.stem.endswith("_error")]
        for frame in frames:
            share = lit_share(frame)
            if share < MIN_LIT_SHARE:
                failures.append(f"{frame.relative_to(root)}: {share:.0%} of its pixels lit, "
                                f"less than {MIN_LIT_SHARE:.0%}: a black frame")
        if "differs from the golden images" not in log:
            failures.append("the regression step's changed scene still matched its golden images")
        scores = [float(s) for s in re.findall(r"psnr ([0-9.]+) dB", log)]
        if not scores:
            failures.append("capture --reference printed no PSNR")
        failures += [f"PSNR {s} dB against the reference, below {MIN_PSNR_DB}" for s in scores
                     if s < MIN_PSNR_DB]
        if failures:
            print(log[-6000:])
    return failures


if __name__ == "__main__":
    if not shutil.which("bash"):
        sys.exit("bash is needed")
    problems = main(pathlib.Path(sys.argv[1]).resolve(), pathlib.Path(sys.argv[2]).resolve())
    for problem in problems:
        print("walkthrough:", problem)
    sys.exit(1 if problems else 0)
