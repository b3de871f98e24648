"""Wall time of the 1D model on the paper's two trials, at the paper's 40 points and at the
converged resolution (80 cells, the default).  Run: .venv/bin/python benchmarks/oned_walltime.py

Prints one table (markdown) to paste into docs/benchmarks.md.  Times are the solver alone
(no plotting), best of three, in one run of this script.
"""

import platform
import time

from foamsmc.config.case import load_case
from foamsmc.oned import run

RESOLUTIONS = {"paper, 40 points": ["numerics.oned.cells=40", "numerics.oned.change_tolerance=0.01"],
               "converged (default)": []}


def main():
    print(f"machine: {platform.processor() or platform.machine()}, Python {platform.python_version()}\n")
    print("| case | resolution | wall time (s) | steps | switch (s) | fill after switch (s) |")
    print("|---|---|---|---|---|---|")
    for name in ("press_rheometer_25", "press_rheometer_75"):
        for label, sets in RESOLUTIONS.items():
            case = load_case(f"cases/{name}.yaml", sets)
            best, r = float("inf"), None
            for _ in range(3):
                t0 = time.perf_counter()
                r = run(case, progress=False)
                best = min(best, time.perf_counter() - t0)
            fill = (r.t_fill - r.t_switch) if r.t_fill and r.t_switch else float("nan")
            print(f"| {name} | {label} | {best:.2f} | {r.steps} | {r.t_switch:.3f} | {fill:.3f} |")


if __name__ == "__main__":
    main()
