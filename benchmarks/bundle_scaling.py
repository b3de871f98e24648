"""Cost of moving fiber bundles (libsmc bundleCloud) against their number.

The tests' tiny strip (40 x 6 cells, 150 mm x 50 mm x 4.5 mm stack), frozen planar elongation
u = (eps x, 0, -eps z), the card's full bundle population of that stack cut down to n segments
(1e3 .. 1e5, and all of it), a few steps of smcBundleFlow with bundle-bundle contact (or
without: --no-contact); prints seconds per step and per segment, the split between sampling the
matrix, lengths, contact and drag, and the ratio to the smallest run.
O(n log n) neighbour search shows as a per-segment cost that grows at most logarithmically.

    python benchmarks/bundle_scaling.py [--steps 5]
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
from test_bundle_flow import flow_case  # noqa: E402  (the same case set-up as the tests)

from foamsmc.bundles import generate  # noqa: E402
from foamsmc.config.case import load_case  # noqa: E402
from test_bundle_flow import CASE  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=5)
    ap.add_argument("--no-contact", dest="contact", action="store_false",
                    help="the kinematics alone, without bundle-bundle contact")
    args = ap.parse_args()
    case = load_case(CASE)
    f, g = case.material.fibers, case.geometry
    population = generate(g.stack_length, case.numerics.foam.strip_width, g.stack_height,
                          bundle_length=f.length, segment_length=2.5e-3, area=f.bundle_area,
                          volume_fraction=f.volume_fraction, seed=0)
    per_bundle = np.diff(population.start) - 1
    total = int(per_bundle.sum())
    print(f"tiny strip stack: {population.count} bundles, {total} segments")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for target in (1_000, 10_000, 100_000, total):
            keep = int(np.searchsorted(np.cumsum(per_bundle), target)) + 1
            start = population.start[:keep + 1]
            nodes = population.nodes[:start[-1]]
            dt = 1e-3
            d = flow_case(Path(tmp) / f"n{target}", lambda c: np.column_stack(
                [c[:, 0], 0 * c[:, 0], -c[:, 2]]), nodes, start, dt=dt, end=args.steps * dt,
                write=args.steps * dt, contact=args.contact)
            log = (d / "log.smcBundleFlow").read_text()
            seconds = float(re.findall(r"bundle seconds (\S+)", log)[-1])
            n = int(per_bundle[:keep].sum())
            rows.append((n, seconds / args.steps))
            split = [float(v) for v in re.findall(r"split \(sample project contact couple\) "
                                                   r"\((\S+) (\S+) (\S+) (\S+)\)", log)[-1]]
            contacts = re.findall(r"  contacts (\S+)", log)[-1]
            print(f"{n:8d} segments: {seconds / args.steps:8.4f} s/step, "
                  f"{seconds / args.steps / n * 1e6:7.2f} us/segment/step; sampling "
                  f"{split[0] / seconds:.0%}, lengths {split[1] / seconds:.0%}, contact "
                  f"{split[2] / seconds:.0%} ({contacts} pairs touching), drag and reaction "
                  f"{split[3] / seconds:.0%}", flush=True)
            if args.contact:
                sweeps = [int(v) for v in re.findall(r"  sweeps (\d+)", log)]
                part = [float(v) for v in re.findall(
                    r"contact split \(find lubricate sweeps finish\) \((\S+) (\S+) (\S+) (\S+)\)",
                    log)[-1]]
                total = max(sum(part), 1e-9)
                print(f"{'':18s}contact: finding pairs {part[0] / total:.0%}, lubrication "
                      f"{part[1] / total:.0%}, sweeps {part[2] / total:.0%} ({min(sweeps)}-"
                      f"{max(sweeps)} per step), statistics {part[3] / total:.0%}", flush=True)
    n0, s0 = rows[0]
    print("\nsegments  s/step   cost ratio  segment ratio  n log n ratio")
    for n, s in rows:
        print(f"{n:8d} {s:8.4f} {s / s0:10.1f} {n / n0:12.1f} {n * np.log(n) / (n0 * np.log(n0)):12.1f}")


if __name__ == "__main__":
    main()
