#!/usr/bin/env python3
"""scripts/soak capture [FRAMES] [--keep DIR]: a long capture with --report (see scripts/soak)."""
import json, os, re, shutil, subprocess, sys, tempfile, threading, time

def main():
    args = sys.argv[1:]
    keep = None
    if "--keep" in args:
        i = args.index("--keep")
        keep = args[i + 1]
        del args[i:i + 2]
    frames = int(args[0]) if args else 10000
    if not 1000 <= frames <= 10000:
        sys.exit(f"soak capture: FRAMES from 1000 to 10000 (the capture limit), got {frames}")
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    subprocess.run([os.path.join(repo, "scripts/build"), "lanterne"], check=True,
                   stdout=sys.stderr)
    work = keep or tempfile.mkdtemp()
    os.makedirs(work, exist_ok=True)
    try:
        return soak(repo, work, frames)
    finally:
        if not keep:
            shutil.rmtree(work, ignore_errors=True)

def soak(repo, work, frames):
    base = open(os.path.join(repo, "configs/tutorial.json")).read()
    base = base.replace('"../content/', f'"{repo}/content/')
    base = re.sub(r'\s*"\$schema":[^\n]*\n', "\n", base)
    scene = os.path.join(work, "scene.json")
    open(scene, "w").write(base)
    script = os.path.join(work, "script.json")
    json.dump({"size": [32, 24],
               "frames": [{"time": 0.01 * k} for k in range(frames)]},
              open(script, "w"))
    report = os.path.join(work, "report.json")
    command = [os.path.join(repo, "build/lanterne"), "capture", scene, "--script", script,
               "--out", os.path.join(work, "out"), "--report", report]
    env = dict(os.environ)
    env.pop("DISPLAY", None)  # EGL surfaceless: no X server needed
    started = time.monotonic()
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                               text=True)
    stamps, rss = [], []
    def sample():
        while process.poll() is None:
            try:
                for line in open(f"/proc/{process.pid}/status"):
                    if line.startswith("VmRSS:"):
                        rss.append(int(line.split()[1]))
            except OSError:
                pass
            time.sleep(0.25)
    sampler = threading.Thread(target=sample)
    sampler.start()
    for line in process.stdout:
        if ".png  t=" in line:
            stamps.append(time.monotonic() - started)
    errors = process.stderr.read()
    status = process.wait()
    sampler.join()
    wall = time.monotonic() - started
    problems = []
    if status != 0:
        problems.append(f"the capture exited {status}: {errors[-2000:]}")
    try:
        written = json.load(open(report))
        if len(written["frames"]) != frames:
            problems.append(f"the report holds {len(written['frames'])} frames, not {frames}")
        elif [f["index"] for f in written["frames"]] != list(range(frames)):
            problems.append("the report's frames are not in order")
    except (OSError, ValueError, KeyError) as e:
        problems.append(f"the report is not valid: {e}")
    if len(stamps) != frames:
        problems.append(f"{len(stamps)} frame lines, not {frames}")
    block = 1000 if frames >= 10000 else frames // 10
    if len(stamps) >= 100 + 2 * block:
        first = stamps[100 + block - 1] - stamps[99]
        last = stamps[-1] - stamps[-block - 1]
        verdict = "ok" if last <= 1.5 * first else "GROWTH"
        print(f"soak capture: {frames} frames in {wall:.1f} s; frames 100-{100 + block - 1}: "
              f"{first:.2f} s, the last {block}: {last:.2f} s (limit {1.5 * first:.2f} s): "
              f"{verdict}")
        if verdict != "ok":
            problems.append("time per frame grows")
    if len(rss) >= 8:
        q = len(rss) // 4
        early, late = max(rss[:q]), max(rss[-q:])
        limit = early * 1.05 + 8 * 1024
        verdict = "ok" if late <= limit else "GROWTH"
        print(f"soak capture: RSS {early / 1024:.1f} MiB (first quarter, largest) -> "
              f"{late / 1024:.1f} MiB (last quarter), limit {limit / 1024:.1f} MiB: {verdict}; "
              f"report {os.path.getsize(report) / 1e6:.1f} MB")
        if verdict != "ok":
            problems.append("memory grows")
    for p in problems:
        print(f"soak capture: {p}", file=sys.stderr)
    return 1 if problems else 0

if __name__ == "__main__":
    sys.exit(main())
