#!/usr/bin/env python3
"""The README's shape and every link of README.md and docs/*.md.

The README is for a newcomer: it opens with the two commands (play, test), stays short
(the methodology lives in docs/), and every relative link, to a file or to a heading,
leads somewhere. Run: readme_test.py SOURCE_DIR; exit 1 with one line per finding.
"""
import pathlib
import re
import sys

MAX_README_LINES = 500  # issue 21: the README a newcomer reads in ten minutes


def headings(text):
    """GitHub's anchors of a Markdown file's headings (outside code fences)."""
    anchors, fence = set(), False
    for line in text.splitlines():
        if line.startswith("```"):
            fence = not fence
            continue
        match = None if fence else re.match(r"#{1,6} (.*)", line)
        if match:
            slug = re.sub(r"[^\w\- ]", "", match.group(1).strip().lower()).replace(" ", "-")
            anchors.add(slug)
    return anchors


def links(text):
    """(target, line number) of each inline Markdown link outside code fences."""
    found, fence = [], False
    for number, line in enumerate(text.splitlines(), 1):
        if line.startswith("```"):
            fence = not fence
            continue
        if not fence:
            for target in re.findall(r"\]\(([^)\s]+)\)", re.sub(r"`[^`]*`", "", line)):
                found.append((target, number))
    return found


def check(root):
    problems = []
    readme = (root / "README.md").read_text()
    lines = readme.splitlines()
    if len(lines) > MAX_README_LINES:
        problems.append(f"README.md: {len(lines)} lines, more than {MAX_README_LINES}")
    opening = "\n".join(lines[:6])
    if not re.search(r"```sh\nscripts/play\b.*\nscripts/test\b", opening):
        problems.append("README.md: does not open with the play and test commands")
    if "## Contents" not in readme:
        problems.append("README.md: no table of contents")
    files = [root / "README.md"] + sorted((root / "docs").glob("*.md"))
    for path in files:
        text = path.read_text()
        for target, number in links(text):
            if re.match(r"[a-z]+://", target) or target.startswith("mailto:"):
                continue
            file_part, _, anchor = target.partition("#")
            destination = (path.parent / file_part).resolve() if file_part else path
            where = f"{path.relative_to(root)}:{number}"
            if not destination.exists():
                problems.append(f"{where}: link to {target}: no such file")
            elif anchor and destination.suffix == ".md" and anchor not in headings(destination.read_text()):
                problems.append(f"{where}: link to {target}: no heading #{anchor} there")
    return problems


if __name__ == "__main__":
    found = check(pathlib.Path(sys.argv[1]).resolve())
    for problem in found:
        print(problem)
    sys.exit(1 if found else 0)
