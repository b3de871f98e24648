"""Laying the 75 % trial's stack without interpenetration (docs/bundles.md, "Laying the stack
without interpenetration").

The stack build-case draws for cases/press_rheometer_75.yaml with a bundles section
(foamsmc.bundles.generate: 23 % fibers, 25 mm bundles of 2.5 mm segments, the card's
cross-section, 4.5 mm high, 4 sheets; the full 600 x 50 mm strip by default, or a patch of it),
laid four ways:

- ``lay``: foamsmc.bundles.laying.lay, projected Gauss-Seidel by colours, over-relaxed by
  ``--omega``, the drawn order at every crossing kept, to 1 % of the thickness t;
  ``--verify`` checks every pair of segments by the tests' independent distance
  (tests/test_bundle_laying.py);
- ``sheets``: the same sheet by sheet: sheet 1 laid, then sheets 1-2 from there, and so on
  (the sheets laid before move little);
- ``jacobi``: the previous relaxation (kept here for the comparison): every pair within t in
  plan, each node moved by the mean of its violated pairs' corrections, the side decided by the
  current heights, the diameter grown from ``--grow-from`` of t over the first half of
  ``--sweeps``, optionally smoothed along each bundle (``--bending``);
- ``deposit``: bundles dropped one by one, bottom sheet first, onto a height map of the pile
  (cells R/2 across), each segment resting on the highest point under it; round bundles.

Reports the pairs left overlapping and the deepest, A_zz, the length gained, the time (wall
and CPU) and the peak memory.  t defaults to 0.05 mm (a flat tape's thickness) for lay and
sheets, to the card's area-equivalent 2R = 0.195 mm for jacobi.

Run: OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bundle_laying.py lay [--patch 600x50]
         [--thickness 0.05] [--omega 1.5] [--seed 1] [--verify]
     ... sheets [--patch 600x50] [--thickness 0.05]
     ... jacobi [--patch 40x15] [--segment 2.5] [--sweeps 1500] [--grow-from 0.2] [--bending 0]
         [--thickness 0.195]
     ... deposit [--patch 40x15] [--segment 2.5]
(lengths in mm; lay on the full strip takes about 15 s on one core)"""

from __future__ import annotations

import argparse
import dataclasses
import resource
import sys
import time
from pathlib import Path

import numpy as np

from foamsmc.bundles import Bundles, generate
from foamsmc.bundles.laying import closest_points, lay

H, AREA, LENGTH, FRACTION = 4.5e-3, 0.03e-6, 25e-3, 0.23
R = float(np.sqrt(AREA / np.pi))


def verify(b: Bundles, thickness: float) -> str:
    """Every pair of segments of different bundles closer than t, by the tests' independent
    distance."""
    from scipy.spatial import cKDTree

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
    from test_bundle_laying import segment_distance

    seg, which = b.segment_nodes(), b.segment_bundle()
    P0, P1 = b.nodes[seg[:, 0]], b.nodes[seg[:, 1]]
    reach = np.linalg.norm(P1 - P0, axis=1).max() + thickness
    pairs = cKDTree(0.5 * (P0 + P1)).query_pairs(reach, output_type="ndarray")
    pairs = pairs[which[pairs[:, 0]] != which[pairs[:, 1]]]
    d = np.concatenate([segment_distance(P0[i], P1[i], P0[j], P1[j])
                        for i, j in (pairs[k:k + 2_000_000].T
                                     for k in range(0, len(pairs), 2_000_000))])
    return (f"independent distance: {len(pairs)} pairs of segments checked, {np.sum(d < thickness)}"
            f" closer than t, {np.sum(d < 0.99 * thickness)} closer than 0.99 t, the closest "
            f"{d.min() / thickness:.5f} t")


def subset(b: Bundles, keep: np.ndarray) -> Bundles:
    """The bundles ``keep`` (bool per bundle) of ``b``."""
    counts = np.diff(b.start)[keep]
    nodes = np.concatenate([b.nodes[b.start[k]:b.start[k + 1]] for k in np.flatnonzero(keep)])
    return Bundles(nodes, np.concatenate([[0], np.cumsum(counts)]), b.sheet[keep],
                   b.tagged[keep], b.area)


def sheet_by_sheet(b: Bundles, thickness: float, omega: float):
    """Sheets 1..k laid from the heights the sheets below were laid to, k = 1, 2, ...; the
    last laying's report."""
    z = b.nodes[:, 2].copy()
    node_sheet = np.repeat(b.sheet, np.diff(b.start))
    for k in range(1, b.sheet.max() + 1):
        keep = b.sheet <= k
        part = subset(dataclasses.replace(b, nodes=np.column_stack([b.nodes[:, :2], z])), keep)
        laid, report = lay(part, H, thickness, omega=omega)
        z[node_sheet <= k] = laid.nodes[:, 2]
        print(f"sheets 1-{k}: {report}", flush=True)
    return dataclasses.replace(b, nodes=np.column_stack([b.nodes[:, :2], z])), report


def jacobi(bundles, height: float, thickness: float, sweeps: int = 3000,
           tolerance: float = 0.01, grow_from: float = 0.2, bending: float = 0.0):
    """The previous relaxation: (laid bundles, (pairs, overlapping, deepest / t, sweeps))."""
    from scipy.spatial import cKDTree

    seg = bundles.segment_nodes()
    P0, P1 = bundles.nodes[seg[:, 0]], bundles.nodes[seg[:, 1]]
    which = bundles.segment_bundle()
    reach = np.linalg.norm(P1 - P0, axis=1).max() + thickness
    pairs = cKDTree(0.5 * (P0 + P1)[:, :2]).query_pairs(reach, output_type="ndarray")
    i, j = pairs[which[pairs[:, 0]] != which[pairs[:, 1]]].T
    _, _, dxy = closest_points(P0[i, :2], P1[i, :2], P0[j, :2], P1[j, :2])
    i, j = i[dxy < thickness], j[dxy < thickness]
    idx = np.stack([seg[i, 0], seg[i, 1], seg[j, 0], seg[j, 1]])
    z = bundles.nodes[:, 2].copy()
    x = bundles.nodes.copy()

    def closest(z):
        x[:, 2] = z
        s, t, _ = closest_points(x[idx[0]], x[idx[1]], x[idx[2]], x[idx[3]])
        w = np.stack([1 - s, s, -(1 - t), -t])
        plan = np.einsum("kp,kpd->pd", w, x[idx][:, :, :2])
        return w, np.sqrt(np.maximum(thickness ** 2 - (plan * plan).sum(1), 0))

    lo, hi = thickness / 2, height - thickness / 2
    inner = np.ones(len(z), bool)
    inner[bundles.start[:-1]] = inner[bundles.start[1:] - 1] = False
    mid = np.flatnonzero(inner)
    np.clip(z, lo, hi, out=z)
    grow = max(sweeps // 2, 1)
    done, refreshed = 0, -20                      # closest points again every 20 sweeps
    while done < sweeps:
        f = min(1.0, grow_from + (1 - grow_from) * done / grow)
        if done - refreshed >= 20:
            w_all, full_all = closest(z)
            dz_all = np.einsum("kp,kp->p", w_all, z[idx])
            if f == 1.0 and not np.any(np.abs(dz_all) < full_all - tolerance * thickness):
                break
            a = np.flatnonzero(np.abs(dz_all) < full_all + 4 * thickness)
            w, full, ia = w_all[:, a], full_all[a], idx[:, a]
            ww = (w * w).sum(0)
            refreshed = done
        done += 1
        need = np.sqrt(np.maximum(full ** 2 - (1 - (1.02 * f) ** 2) * thickness ** 2, 0))
        dz = np.einsum("kp,kp->p", w, z[ia])
        short = np.abs(dz) < need
        delta = np.where(short, np.where(dz >= 0, 1.0, -1.0) * need - dz, 0.0)
        move = np.bincount(ia.ravel(), (w * delta / ww).ravel(), len(z))
        count = np.bincount(ia.ravel(), np.tile(short, 4).astype(float), len(z))
        z += move / np.maximum(count, 1)
        if bending > 0:
            z[mid] += 0.5 * bending * (z[mid - 1] - 2 * z[mid] + z[mid + 1])
        np.clip(z, lo, hi, out=z)
    w_all, full_all = closest(z)
    depth = full_all - np.abs(np.einsum("kp,kp->p", w_all, z[idx]))
    return (dataclasses.replace(bundles, nodes=x),
            (len(i), int(np.sum(depth > 0)), float(depth.max(initial=0) / thickness), done))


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
    ap.add_argument("method", choices=["lay", "sheets", "jacobi", "deposit"])
    ap.add_argument("--patch", help="stack patch, mm (x by y); default 600x50 (the 75 %% "
                    "trial's strip) for lay and sheets, 40x15 otherwise")
    ap.add_argument("--segment", type=float, default=2.5, help="segment length, mm")
    ap.add_argument("--thickness", type=float, help="the contact thickness t, mm")
    ap.add_argument("--omega", type=float, default=1.5, help="lay, sheets: over-relaxation")
    ap.add_argument("--verify", action="store_true", help="lay: the independent distance check")
    ap.add_argument("--sweeps", type=int, default=1500, help="jacobi")
    ap.add_argument("--grow-from", type=float, default=0.2, help="jacobi")
    ap.add_argument("--bending", type=float, default=0.0, help="jacobi")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    flat = a.method in ("lay", "sheets")
    L, W = (float(v) * 1e-3 for v in (a.patch or ("600x50" if flat else "40x15")).split("x"))
    t = a.thickness * 1e-3 if a.thickness else (0.05e-3 if flat else 2 * R)
    b = generate(L, W, H, bundle_length=LENGTH, segment_length=a.segment * 1e-3, area=AREA,
                 volume_fraction=FRACTION, sheets=4, seed=a.seed)
    print(f"{b.count} bundles, {len(b.segments())} segments in {L * 1e3:g} x {W * 1e3:g} x "
          f"{H * 1e3:g} mm, t = {t * 1e3:g} mm", flush=True)
    wall, cpu = time.perf_counter(), time.process_time()
    if a.method == "lay":
        laid, report = lay(b, H, t, omega=a.omega)
        print(report)
    elif a.method == "sheets":
        laid, report = sheet_by_sheet(b, t, a.omega)
    elif a.method == "jacobi":
        laid, (pairs, left, deepest, done) = jacobi(b, H, t, a.sweeps, grow_from=a.grow_from,
                                                    bending=a.bending)
        lengths = np.linalg.norm(laid.segments(), axis=1).sum()
        print(f"{pairs} crossing pairs, {left} overlapping after {done} sweeps (the deepest "
              f"{deepest:.2%} of t), A_zz {laid.orientation_tensor()[2, 2]:.2g}; length gained "
              f"{lengths / np.linalg.norm(b.segments(), axis=1).sum() - 1:.2%}")
    else:
        deposit(b, L, W)
        return
    print(f"{time.perf_counter() - wall:.1f} s wall, {time.process_time() - cpu:.1f} s CPU, "
          f"peak {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")
    if a.verify:
        print(verify(laid, t))


if __name__ == "__main__":
    main()
