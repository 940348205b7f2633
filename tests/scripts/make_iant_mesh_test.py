#!/usr/bin/env python3
"""Tests scripts/make_iant_mesh.py: the committed chassis (models/iant/meshes) is what the
script writes, byte for byte; the shell fills the URDF's chassis box (0.24 x 0.18 x 0.06 m,
centred) and no more; it is closed (every edge shared by exactly two triangles, in opposite
directions); and every triangle is counter-clockwise seen from outside (its normal points
away from the centre, as OpenGL's front faces must for the renderer's culling)."""

import collections
import filecmp
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
MESHES = os.path.join(ROOT, "models", "iant", "meshes")


def fail(message):
    print("FAIL: " + message, file=sys.stderr)
    sys.exit(1)


def read_obj(path):
    verts, tris = [], []
    with open(path, encoding="ascii") as f:
        for line in f:
            parts = line.split()
            if parts and parts[0] == "v":
                verts.append(tuple(float(x) for x in parts[1:4]))
            elif parts and parts[0] == "f":
                tris.append(tuple(int(p.split("/")[0]) - 1 for p in parts[1:4]))
    return verts, tris


def main():
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "make_iant_mesh.py"), out], check=True,
                       stdout=subprocess.DEVNULL)
        for name in ("chassis.obj", "chassis.mtl"):
            if not filecmp.cmp(os.path.join(out, name), os.path.join(MESHES, name), shallow=False):
                fail(name + " differs from the committed one: rerun scripts/make_iant_mesh.py")
        verts, tris = read_obj(os.path.join(out, "chassis.obj"))
    if not tris:
        fail("no triangles")
    for axis, half in enumerate((0.12, 0.09, 0.03)):
        lo = min(v[axis] for v in verts)
        hi = max(v[axis] for v in verts)
        if abs(lo + half) > 1e-6 or abs(hi - half) > 1e-6:
            fail("axis %d spans [%g, %g], not the chassis box's [%g, %g]" % (axis, lo, hi, -half, half))
    # Closed: each directed edge once, and its reverse once (positions, as the shell's
    # smooth-shaded rings repeat a position with another normal).
    key = lambda i: tuple(round(c, 6) for c in verts[i])
    edges = collections.Counter()
    for a, b, c in tris:
        for p, q in ((a, b), (b, c), (c, a)):
            edges[(key(p), key(q))] += 1
    for (p, q), n in edges.items():
        if n != 1 or edges.get((q, p), 0) != 1:
            fail("edge %s -> %s: %d times, its reverse %d: the shell is not closed and consistently wound"
                 % (p, q, n, edges.get((q, p), 0)))
    # Outward: the face normal (counter-clockwise) points away from the centre (the shell
    # is convex, so the centre is inside).
    for a, b, c in tris:
        pa, pb, pc = verts[a], verts[b], verts[c]
        u = [pb[k] - pa[k] for k in range(3)]
        w = [pc[k] - pa[k] for k in range(3)]
        n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
        centroid = [(pa[k] + pb[k] + pc[k]) / 3 for k in range(3)]
        if sum(n[k] * centroid[k] for k in range(3)) <= 0:
            fail("triangle %s faces inward" % ((a + 1, b + 1, c + 1),))
    print("make_iant_mesh_test: ok (%d vertices, %d triangles)" % (len(verts), len(tris)))


if __name__ == "__main__":
    main()
