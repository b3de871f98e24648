"""Can the card's stack of round bundles be laid without interpenetration? (docs/bundles.md)

A patch of the 75 % trial's stack (foamsmc.bundles.generate: 23 % fibers, 25 mm bundles of
the card's equivalent radius R = 0.098 mm, 4.5 mm high), laid two ways:

- ``relax``: foamsmc.bundles.laying.lay, the nodes moved in z only (the plan view, hence the
  planar orientation, kept) until no two segments are closer than the contact diameter (2R, or
  ``--thickness`` for a flat tape), the diameter grown from ``--grow-from`` of it over the
  first half of the sweeps, optionally with a bending smoothing of z along each bundle
  (``--bending``);
- ``deposit``: bundles dropped one by one, bottom sheet first, onto a height map of the pile
  (cells R/2 across), each segment resting on the highest point under it.

Reports the pairs still overlapping and the deepest, A_zz and the length gained (relax), or the
pile's height against the stack's (deposit).

Run: .venv/bin/python benchmarks/bundle_laying.py relax [--patch 40x15] [--segment 2.5]
         [--sweeps 1500] [--grow-from 0.2] [--bending 0] [--thickness 0.05]
     .venv/bin/python benchmarks/bundle_laying.py deposit [--patch 40x15] [--segment 2.5]
(lengths in mm; a 40 x 15 mm patch takes about a minute)"""

from __future__ import annotations

import argparse

import numpy as np

from foamsmc.bundles import generate
from foamsmc.bundles.laying import lay

H, AREA, LENGTH, FRACTION = 4.5e-3, 0.03e-6, 25e-3, 0.23
R = float(np.sqrt(AREA / np.pi))


def relax(b, sweeps: int, grow_from: float, bending: float, thickness: float) -> None:
    laid, report = lay(b, H, thickness, sweeps, grow_from=grow_from, bending=bending)
    lengths = np.linalg.norm(laid.segments(), axis=1).sum()
    print(f"{report}; length gained {lengths / np.linalg.norm(b.segments(), axis=1).sum() - 1:.2%}")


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
    ap.add_argument("--thickness", type=float, help="relax: the contact diameter, mm "
                    "(default the card's area-equivalent 2R, 0.195 mm)")
    a = ap.parse_args()
    L, W = (float(v) * 1e-3 for v in a.patch.split("x"))
    b = generate(L, W, H, bundle_length=LENGTH, segment_length=a.segment * 1e-3, area=AREA,
                 volume_fraction=FRACTION, sheets=4, seed=a.seed)
    if a.method == "relax":
        relax(b, a.sweeps, a.grow_from, a.bending, a.thickness * 1e-3 if a.thickness else 2 * R)
    else:
        deposit(b, L, W)


if __name__ == "__main__":
    main()
