#!/usr/bin/env python3
"""Writes knot.obj: a (2,3) torus knot tube, 64 x 8 quads (1024 triangles), with
smooth normals and UVs broken as in a public knot model: every vt is 0 or 0.1, and
only the ring j == 0 uses (0, 0.1), so a few triangles have UV area and most none."""
import math

P, Q, N, M, R = 2, 3, 64, 8, 0.35


def curve(t):
    r = 2 + math.cos(Q * t)
    return (r * math.cos(P * t), r * math.sin(P * t), -math.sin(Q * t))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def unit(a):
    n = math.sqrt(sum(x * x for x in a))
    return tuple(x / n for x in a)


lines = ["# (2,3) torus knot, vt all 0 or 0.1: see make_knot.py", "vt 0 0", "vt 0.1 0.1", "vt 0 0.1"]
for i in range(N):
    t = 2 * math.pi * i / N
    c, c2 = curve(t), curve(t + 1e-4)
    tangent = unit(sub(c2, c))
    side = unit(cross(tangent, (0, 0, 1)))
    up = cross(side, tangent)
    for j in range(M):
        a = 2 * math.pi * j / M
        n = tuple(math.cos(a) * s + math.sin(a) * u for s, u in zip(side, up))
        p = tuple(x + R * y for x, y in zip(c, n))
        lines.append("v %.6f %.6f %.6f" % p)
        lines.append("vn %.6f %.6f %.6f" % n)
for i in range(N):
    for j in range(M):
        a, b = i * M + j, ((i + 1) % N) * M + j
        c, d = i * M + (j + 1) % M, ((i + 1) % N) * M + (j + 1) % M
        def corner(k):
            ring = k % M
            vt = 3 if ring == 0 and (k // M) % 2 == 0 else 1 + (k // M + ring) % 2
            return "%d/%d/%d" % (k + 1, vt, k + 1)
        lines.append("f %s %s %s" % (corner(a), corner(b), corner(d)))
        lines.append("f %s %s %s" % (corner(a), corner(d), corner(c)))
open("knot.obj", "w").write("\n".join(lines) + "\n")
