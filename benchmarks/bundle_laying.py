"""Can the card's stack of round bundles be laid without interpenetration? (docs/bundles.md)

A patch of the 75 % trial's stack (foamsmc.bundles.generate: 23 % fibers, 25 mm bundles of
the card's equivalent radius R = 0.098 mm, 4.5 mm high), laid two ways:

- ``relax``: the nodes move in z only (the plan view, hence the planar orientation, is kept),
  every pair of segments of different bundles whose axes pass within 2R in plan is pushed apart
  to 2R (Jacobi projection, each node moved by the mean of its pairs' corrections, clamped to
  [R, h - R]), the radius grown from ``--grow-from`` of 2R to 2R over the first half of the
  sweeps, optionally with a bending smoothing of z along each bundle (``--bending``);
- ``deposit``: bundles dropped one by one, bottom sheet first, onto a height map of the pile
  (cells R/2 across), each segment resting on the highest point under it.

Reports the pairs still overlapping (and deeper than 1 % of 2R), A_zz and the length gained
(relax), or the pile's height against the stack's (deposit).

Run: .venv/bin/python benchmarks/bundle_laying.py relax [--patch 40x15] [--segment 2.5]
         [--sweeps 1500] [--grow-from 0.2] [--bending 0]
     .venv/bin/python benchmarks/bundle_laying.py deposit [--patch 40x15] [--segment 2.5]
(lengths in mm; a 40 x 15 mm patch takes about a minute)"""

from __future__ import annotations

import argparse

import numpy as np
from scipy.spatial import cKDTree

from foamsmc.bundles import generate

H, AREA, LENGTH, FRACTION = 4.5e-3, 0.03e-6, 25e-3, 0.23
R = float(np.sqrt(AREA / np.pi))


def closest_in_plan(p0, p1, q0, q1):
    """Parameters s, t (0..1) of the closest points of the 2D segments p0-p1 and q0-q1, and
    their distance (Ericson, Real-Time Collision Detection, 5.1.9)."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a, e, f = (d1 * d1).sum(1), (d2 * d2).sum(1), (d2 * r).sum(1)
    c, b = (d1 * r).sum(1), (d1 * d2).sum(1)
    den = a * e - b * b
    s = np.where(den > 1e-12 * a * e, np.clip((b * f - c * e) / np.where(den > 0, den, 1), 0, 1), 0)
    t = (b * s + f) / e
    s = np.where(t < 0, np.clip(-c / a, 0, 1), np.where(t > 1, np.clip((b - c) / a, 0, 1), s))
    t = np.clip(t, 0, 1)
    gap = p0 + d1 * s[:, None] - q0 - d2 * t[:, None]
    return s, t, np.sqrt((gap * gap).sum(1))


def relax(b, sweeps: int, grow_from: float, bending: float) -> None:
    seg = b.segment_nodes()
    P0, P1 = b.nodes[seg[:, 0]], b.nodes[seg[:, 1]]
    which = b.segment_bundle()
    pairs = cKDTree(0.5 * (P0 + P1)[:, :2]).query_pairs(
        np.linalg.norm(P1 - P0, axis=1).max() + 2 * R, output_type="ndarray")
    pairs = pairs[which[pairs[:, 0]] != which[pairs[:, 1]]]
    i, j = pairs.T
    s, t, dxy = closest_in_plan(P0[i, :2], P1[i, :2], P0[j, :2], P1[j, :2])
    near = dxy < 2 * R
    i, j, s, t, dxy = i[near], j[near], s[near], t[near], dxy[near]
    print(f"{len(seg)} segments, {len(i)} pairs within 2R in plan ({2 * len(i) / len(seg):.0f} "
          f"per segment)")
    idx = np.stack([seg[i, 0], seg[i, 1], seg[j, 0], seg[j, 1]])
    w = np.stack([1 - s, s, -(1 - t), -t])
    ww = (w * w).sum(0)
    z = b.nodes[:, 2].copy()
    inner = np.ones(len(z), bool)
    inner[b.start[:-1]] = inner[b.start[1:] - 1] = False
    mid = np.flatnonzero(inner)

    def overlaps(zz, radius):
        dz = np.einsum("kp,kp->p", w, zz[idx])
        need = np.sqrt(np.maximum(radius ** 2 - dxy ** 2, 0))
        return dz, need

    for sweep in range(sweeps + 1):
        f = min(1.0, grow_from + (1 - grow_from) * sweep / max(sweeps // 2, 1))
        dz, need = overlaps(z, 2 * R * 1.02 * f)
        short = np.abs(dz) < need
        if sweep % max(sweeps // 10, 1) == 0 or sweep == sweeps:
            dz1, need1 = overlaps(z, 2 * R)
            depth = need1 - np.abs(dz1)
            print(f"sweep {sweep:5d}  radius {f:.2f} x R: {np.sum(depth > 0):7d} pairs overlap, "
                  f"{np.sum(depth > 0.01 * 2 * R):7d} deeper than 1 % of 2R, the deepest "
                  f"{depth.max() / (2 * R):.2f} of 2R", flush=True)
        if sweep == sweeps:
            break
        delta = np.where(short, np.where(dz >= 0, 1.0, -1.0) * need - dz, 0.0)
        corr = np.bincount(idx.ravel(), (w * delta / ww).ravel(), len(z))
        count = np.bincount(idx.ravel(), np.tile(short, 4).astype(float), len(z))
        z += corr / np.maximum(count, 1)
        if bending > 0:
            z[mid] += 0.5 * bending * (z[mid - 1] - 2 * z[mid] + z[mid + 1])
        np.clip(z, R, H - R, out=z)
    nodes = b.nodes.copy()
    nodes[:, 2] = z
    d = nodes[seg[:, 1]] - nodes[seg[:, 0]]
    lengths = np.linalg.norm(d, axis=1)
    p = d / lengths[:, None]
    A = np.einsum("s,si,sj->ij", lengths, p, p) / lengths.sum()
    print(f"A_xx {A[0, 0]:.3f}, A_yy {A[1, 1]:.3f}, A_zz {A[2, 2]:.4f}; length gained "
          f"{lengths.sum() / np.linalg.norm(P1 - P0, axis=1).sum() - 1:.2%}")


def deposit(b, L: float, W: float) -> None:
    cell = R / 2
    nx, ny = int(L / cell) + 2, int(W / cell) + 2
    top = np.zeros((nx, ny))
    across = np.linspace(-R, R, 5)
    sag = R - np.sqrt(np.maximum(R * R - across ** 2, 0))     # a round bundle's underside
    for k in np.argsort(b.nodes[b.start[:-1], 2], kind="stable"):   # bottom sheet first
        P = b.nodes[b.start[k]:b.start[k + 1]]
        d = P[1:, :2] - P[:-1, :2]
        n = np.column_stack([-d[:, 1], d[:, 0]]) / np.linalg.norm(d, axis=1)[:, None]
        u = np.linspace(0, 1, int(np.ceil(np.linalg.norm(d, axis=1).max() / cell)) + 1)
        along = P[:-1, None, :2] + u[None, :, None] * d[:, None, :]
        foot = along[:, :, None, :] + across[None, None, :, None] * n[:, None, None, :]
        ix = np.clip((foot[..., 0] / cell).astype(int), 0, nx - 1)
        iy = np.clip(((foot[..., 1] + W / 2) / cell).astype(int), 0, ny - 1)
        rest = (top[ix, iy] + sag).max(axis=(1, 2)) + R        # each segment's axis, resting
        zn = np.concatenate([[rest[0]], np.maximum(rest[:-1], rest[1:]), [rest[-1]]])
        zs = zn[:-1, None] + u[None, :] * (zn[1:, None] - zn[:-1, None])
        np.maximum.at(top, (ix, iy), zs[:, :, None] + R - sag)
    inner = top[nx // 10:-nx // 10, ny // 10:-ny // 10]
    print(f"{b.count} bundles deposited: the pile is {inner.mean() * 1e3:.1f} mm high on average "
          f"({inner.max() * 1e3:.1f} mm at most) against the stack's {H * 1e3:g} mm")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("method", choices=["relax", "deposit"])
    ap.add_argument("--patch", default="40x15", help="stack patch, mm (x by y)")
    ap.add_argument("--segment", type=float, default=2.5, help="segment length, mm")
    ap.add_argument("--sweeps", type=int, default=1500)
    ap.add_argument("--grow-from", type=float, default=0.2)
    ap.add_argument("--bending", type=float, default=0.0)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    L, W = (float(v) * 1e-3 for v in a.patch.split("x"))
    b = generate(L, W, H, bundle_length=LENGTH, segment_length=a.segment * 1e-3, area=AREA,
                 volume_fraction=FRACTION, sheets=4, seed=a.seed)
    if a.method == "relax":
        relax(b, a.sweeps, a.grow_from, a.bending)
    else:
        deposit(b, L, W)


if __name__ == "__main__":
    main()
