#!/usr/bin/env python3
"""OBJ files whose loading cost grew faster than their size (issue 20), each with a
scene.json beside it, for `/usr/bin/time -v lanterne check DIR/CASE/scene.json`.

    tests/data/obj_growth/generate.py DIR [CASE ...]   (default: every case)

Cases (sizes of the issue's measurements):
  same_face   65,536 faces on 3 vertices (a 512 KB file): normals per corner
  disc_fan    a 65,536-segment disc fan (a cylinder cap): normals at its center
  cone        a 65,536-segment cone (apex normals spread over 360 degrees)
  convex      one 80,000-corner convex polygon (a circle): ear clipping
  star        one 80,000-corner concave polygon (a star, alternate corners reflex)
  continued   a comment continued by 400,000 lines of a backslash
  over_limit  a 255 MiB file of 2^25 faces, more than the 2^24 triangles of one mesh
The unit tests make small instances of the same shapes (tests/io/obj_growth_test.cpp).
"""
import math
import os
import sys


def same_face(out):
    out.write("v 0 0 0\nv 1 0 0\nv 0 1 0\n")
    out.write("f 1 2 3\n" * 65536)


def disc_fan(out, n=65536):
    out.write("v 0 0 0\n")
    for i in range(n):
        a = 2 * math.pi * i / n
        out.write("v %.9f %.9f 0\n" % (math.cos(a), math.sin(a)))
    for i in range(n):
        out.write("f 1 %d %d\n" % (2 + i, 2 + (i + 1) % n))


def cone(out, n=65536):
    out.write("v 0 0 1\n")
    for i in range(n):
        a = 2 * math.pi * i / n
        out.write("v %.9f %.9f 0\n" % (math.cos(a), math.sin(a)))
    for i in range(n):
        out.write("f 1 %d %d\n" % (2 + i, 2 + (i + 1) % n))


def polygon(out, n, radius):
    for i in range(n):
        a = 2 * math.pi * i / n
        r = radius(i)
        out.write("v %.9f %.9f 0\n" % (r * math.cos(a), r * math.sin(a)))
    out.write("f " + " ".join(str(i + 1) for i in range(n)) + "\n")


def convex(out):
    polygon(out, 80000, lambda i: 1.0)


def star(out):
    polygon(out, 80000, lambda i: 1.0 if i % 2 == 0 else 0.5)


def continued(out):
    out.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    out.write("# a comment continued by lines of a backslash \\\n")
    out.write("\\\n" * 400000)
    out.write("end\n")


def over_limit(out):
    out.write("v 0 0 0\nv 1 0 0\nv 0 1 0\n")
    chunk = "f 1 2 3\n" * 65536
    for _ in range((255 * 1024 * 1024 - 32) // len(chunk)):
        out.write(chunk)


CASES = {f.__name__: f for f in (same_face, disc_fan, cone, convex, star, continued, over_limit)}


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    root = sys.argv[1]
    for name in sys.argv[2:] or list(CASES):
        folder = os.path.join(root, name)
        os.makedirs(folder, exist_ok=True)
        with open(os.path.join(folder, "mesh.obj"), "w") as out:
            CASES[name](out)
        with open(os.path.join(folder, "scene.json"), "w") as out:
            out.write('{"objects": [{"mesh": "mesh.obj"}]}\n')


if __name__ == "__main__":
    main()
