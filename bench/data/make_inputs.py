#!/usr/bin/env python3
"""Inputs of the geometry benchmarks, written once into a directory (bench/run passes
bench/.build/data) and reused while this file is unchanged:

  plate.stl        a perforated plate, a closed CAD-like part with 8 x 6 through-holes
                   (about 130k triangles, binary STL, 6.3 MB like the thesis's 6.45 MB
                   bracket): the hole-detection workload. Each hole has two rims of
                   HOLE_SEGMENTS edges, so the listing must find 96 loops.
  torus_1m.stl     a 1000 x 500 torus grid, 1,000,000 triangles, binary STL (loading)
  torus_noisy.ply  a 500 x 200 torus grid (200k triangles) with deterministic radial
                   noise, binary PLY (Taubin smoothing, Poisson-disk sampling)
  points_1m.xyz    1,000,000 points sampled area-weighted on examples/data/bunny.obj
                   (scaled to unit size), ASCII XYZ (kNN, normals, voxel downsampling)

Deterministic (NumPy's PCG64 with fixed seeds), so every implementation and every run
reads the same bytes. Usage: make_inputs.py OUTDIR"""

import os
import struct
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HOLE_SEGMENTS = 640     # edges around each hole
SQUARE_SEGMENTS = 32    # edges around each cell's square (the plate between holes)


def write_stl(path, verts, tris):
    """Binary STL; every triangle's corners are copies of the shared float32 vertices, so
    a reader that welds equal positions gets the indexed mesh back."""
    v = verts.astype(np.float32)
    a, b, c = v[tris[:, 0]], v[tris[:, 1]], v[tris[:, 2]]
    n = np.cross(b - a, c - a)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
    rec = np.zeros(len(tris), dtype=[("n", "<f4", 3), ("a", "<f4", 3), ("b", "<f4", 3),
                                     ("c", "<f4", 3), ("attr", "<u2")])
    rec["n"], rec["a"], rec["b"], rec["c"] = n, a, b, c
    with open(path, "wb") as f:
        f.write(b"tgLang bench input".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        f.write(rec.tobytes())


def write_ply(path, verts, tris):
    with open(path, "wb") as f:
        f.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {len(verts)}\n"
                 "property double x\nproperty double y\nproperty double z\n"
                 f"element face {len(tris)}\nproperty list uchar int vertex_indices\n"
                 "end_header\n").encode())
        f.write(verts.astype("<f8").tobytes())
        rec = np.zeros(len(tris), dtype=[("n", "u1"), ("i", "<i4", 3)])
        rec["n"], rec["i"] = 3, tris
        f.write(rec.tobytes())


def torus_grid(nu, nv, R=3.0, r=1.0, noise=0.0, seed=0):
    u = np.arange(nu) * (2 * np.pi / nu)
    v = np.arange(nv) * (2 * np.pi / nv)
    U, V = np.meshgrid(u, v, indexing="ij")
    rr = r + (np.random.default_rng(seed).uniform(-noise, noise, U.shape) if noise else 0.0)
    verts = np.stack([(R + rr * np.cos(V)) * np.cos(U), (R + rr * np.cos(V)) * np.sin(U),
                      rr * np.sin(V)], axis=-1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    a = i * nv + j
    b = ((i + 1) % nu) * nv + j
    c = ((i + 1) % nu) * nv + (j + 1) % nv
    d = i * nv + (j + 1) % nv
    tris = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                           np.stack([a, c, d], -1).reshape(-1, 3)])
    return verts, tris


def perforated_plate(cols=8, rows=6, cell=20.0, radius=6.0, thickness=5.0,
                     n=HOLE_SEGMENTS, m=SQUARE_SEGMENTS):
    """A plate of cols x rows square cells, each with a round through-hole. Top and bottom
    of each cell: the ring between its square (m points, shared with the neighbours) and
    its hole (n points), zipped by angle into triangles; hole walls and the plate's rim:
    two triangles per segment. Closed, manifold, genus cols * rows."""
    verts, index = [], {}
    step = cell / (m // 4)

    def vid(x, y, z):
        # square points lie on a lattice of spacing `step`: key them by lattice index so
        # cells share their sides exactly
        key = (round(x / step), round(y / step), z)
        if key not in index:
            index[key] = len(verts)
            verts.append((key[0] * step, key[1] * step, z))
        return index[key]

    def circle_vertex(cx, cy, k, z):
        t = 1.25 * np.pi + 2 * np.pi * k / n
        verts.append((cx + radius * np.cos(t), cy + radius * np.sin(t), z))
        return len(verts) - 1

    tris = []
    h = cell / 2
    q = m // 4
    for ci in range(cols):
        for cj in range(rows):
            cx, cy = (ci + 0.5) * cell, (cj + 0.5) * cell
            # the square ccw from its (-h, -h) corner, q segments per side
            sq = []
            for k in range(m):
                side, f = divmod(k, q)
                s = -h + 2 * h * f / q
                x, y = [(s, -h), (h, s), (-s, h), (-h, -s)][side]
                sq.append((cx + x, cy + y))
            # angle of each square point from 225 degrees, as a fraction of a turn
            ts = [((np.arctan2(y - cy, x - cx) - 1.25 * np.pi) / (2 * np.pi)) % 1.0 for x, y in sq]
            ts[0] = 0.0
            for z, up in ((thickness, True), (0.0, False)):
                S = [vid(x, y, z) for x, y in sq]
                C = [circle_vertex(cx, cy, k, z) for k in range(n)]
                if up:
                    top_circle = C
                else:
                    bottom_circle = C
                i = j = 0
                while i < n or j < m:
                    tc = (i + 1) / n
                    tsn = ts[j + 1] if j + 1 < m else 1.0
                    if j >= m or (i < n and tc < tsn):
                        tri = (S[j % m], C[(i + 1) % n], C[i])
                        i += 1
                    else:
                        tri = (S[j], S[(j + 1) % m], C[i % n])
                        j += 1
                    tris.append(tri if up else tri[::-1])
            for k in range(n):
                t0, t1 = top_circle[k], top_circle[(k + 1) % n]
                b0, b1 = bottom_circle[k], bottom_circle[(k + 1) % n]
                tris += [(t0, t1, b1), (t0, b1, b0)]
    # the plate's rim: walk the outer boundary ccw on the lattice
    W, H = cols * cell, rows * cell
    rim = ([(x * step, 0.0) for x in range(round(W / step))] +
           [(W, y * step) for y in range(round(H / step))] +
           [(W - x * step, H) for x in range(round(W / step))] +
           [(0.0, H - y * step) for y in range(round(H / step))])
    for k in range(len(rim)):
        (ax, ay), (bx, by) = rim[k], rim[(k + 1) % len(rim)]
        at, bt = vid(ax, ay, thickness), vid(bx, by, thickness)
        ab, bb = vid(ax, ay, 0.0), vid(bx, by, 0.0)
        tris += [(bt, at, ab), (bt, ab, bb)]
    return np.array(verts, dtype=np.float64), np.array(tris, dtype=np.int64)


def bunny_points(count, seed=1):
    verts, tris = [], []
    with open(os.path.join(ROOT, "examples/data/bunny.obj")) as f:
        for line in f:
            p = line.split()
            if p and p[0] == "v":
                verts.append([float(x) for x in p[1:4]])
            elif p and p[0] == "f":
                tris.append([int(x) - 1 for x in p[1:4]])
    V, F = np.array(verts), np.array(tris)
    V = (V - V.min(0)) / (V.max(0) - V.min(0)).max()
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    rng = np.random.default_rng(seed)
    t = rng.choice(len(F), size=count, p=area / area.sum())
    r1, r2 = np.sqrt(rng.random(count))[:, None], rng.random(count)[:, None]
    return (1 - r1) * a[t] + r1 * (1 - r2) * b[t] + r1 * r2 * c[t]


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    stamp = os.path.join(out, "inputs.stamp")
    me = open(__file__, "rb").read()
    if os.path.exists(stamp) and open(stamp, "rb").read() == me:
        return
    v, t = perforated_plate()
    write_stl(os.path.join(out, "plate.stl"), v, t)
    print(f"plate.stl: {len(v)} vertices, {len(t)} triangles")
    v, t = torus_grid(1000, 500)
    write_stl(os.path.join(out, "torus_1m.stl"), v, t)
    v, t = torus_grid(500, 200, noise=0.02, seed=2)
    write_ply(os.path.join(out, "torus_noisy.ply"), v, t)
    np.savetxt(os.path.join(out, "points_1m.xyz"), bunny_points(1_000_000), fmt="%.9f")
    open(stamp, "wb").write(me)


if __name__ == "__main__":
    main()
