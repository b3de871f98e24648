"""How far the outer iterations of one smcFoam step are from convergence when the force test
stops them (docs/foam.md, "Outer iterations").

From write times of a finished run, one time step is repeated serially with the force test off
and ``--iterations`` outer iterations, for each variant (the fiber stress's
stabilisationIsotropic, the phase fraction once per step). Reported per time and variant: the
force after the last iteration (the step's converged force, to the drift left), and where the
force test of the case (relative change below the tolerance for 5 iterations) would have
stopped, with the force's error there. Writes OUT/outer_iterations.csv and .png.

Run: .venv/bin/python benchmarks/outer_iterations.py RUN [--time 0.9 --time 1.5]
         [--iterations 300] [--stabilisation 0.1 --stabilisation 0.01] [-o OUT]
(in the environment of etc/bashrc; RUN: a case of foamsmc build-case after its run, its times
reconstructed; a step takes about 7 s per 300 iterations on the 160 x 6 strip)"""

from __future__ import annotations

import argparse
import csv
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np

from foamsmc.foam import dictionary



def window_stop(F: np.ndarray, tol: float, window: int = 5) -> int | None:
    """The iteration (1-based) at which the force test stops: the relative change stayed at or
    below ``tol`` for ``window`` iterations (smcFoam's pressPimpleControl)."""
    n = 0
    for k in range(1, len(F)):
        n = n + 1 if abs(F[k] - F[k - 1]) <= tol * abs(F[k]) else 0
        if n >= window:
            return k + 1
    return None


def one_step(run: Path, time: str, work: Path, iterations: int, stabilisation: float,
             alpha_each_iteration: bool, env: dict, pimple: tuple = (),
             orientation: tuple = ()) -> np.ndarray:
    """The force after each outer iteration of the step after ``time``."""
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    for item in (time, "constant", "system"):
        shutil.copytree(run / item, work / item)
    dt = dictionary.number(run / "system/controlDict", "maxDeltaT")
    sub = [(work / "system/controlDict", r"^endTime\s+[^;]+;", f"endTime {float(time) + dt:.12g};"),
           (work / "system/controlDict", r"^startFrom\s+[^;]+;", "startFrom latestTime;"),
           (work / "system/fvSolution", r"^(\s*)nOuterCorrectors\s+\d+;", rf"\1nOuterCorrectors {iterations};"),
           (work / "system/fvSolution", r"^(\s*)forceTolerance\s+[^;]+;", r"\1forceTolerance 0;"),
           (work / "system/fvSolution", r"^(\s*)alphaOuterCorrectors\s+\w+;",
            rf"\1alphaOuterCorrectors {'yes' if alpha_each_iteration else 'no'};"),
           (work / "constant/orientationProperties", r"^stabilisationIsotropic\s+[^;]+;",
            f"stabilisationIsotropic {stabilisation:g};")]
    for entry in pimple:
        key, value = entry.split("=", 1)
        fv = work / "system/fvSolution"
        if re.search(rf"^\s*{key}\s+[^;]*;", fv.read_text(), re.M):    # the case has it: replace
            sub.append((fv, rf"^(\s*){key}\s+[^;]*;", rf"\g<1>{key} {value};"))
        else:
            sub.append((fv, rf"^(\s*)PIMPLE\s*\{{", rf"\g<0>\n\1    {key} {value};"))
    for entry in orientation:
        key, value = entry.split("=", 1)
        sub.append((work / "constant/orientationProperties", r"^stabilisationIsotropic[^\n]*$",
                    rf"\g<0>\n{key} {value};"))
    for path, pattern, value in sub:
        text = path.read_text()
        path.write_text(re.sub(pattern, value, text, count=1, flags=re.M))
    log = subprocess.run(["smcFoam", "-case", str(work)], env=env, capture_output=True,
                         text=True).stdout
    (work / "log.smcFoam").write_text(log)
    # the first step only: a step cut to land on a write time leaves a second one before endTime
    steps = re.split(r"^Time = ", log, flags=re.M)
    first = steps[1] if len(steps) > 1 else ""
    return np.array([float(f) for f in re.findall(r"PIMPLE: force (\S+) N", first)])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--time", action="append", help="write times to start from")
    ap.add_argument("--iterations", type=int, default=300)
    ap.add_argument("--stabilisation", type=float, action="append",
                    help="stabilisationIsotropic values (default 0.1 and 0.01)")
    ap.add_argument("--pimple", action="append", default=[], metavar="KEY=VALUE",
                    help="an entry added to the PIMPLE dictionary (an experiment's switch)")
    ap.add_argument("--orientation", action="append", default=[], metavar="KEY=VALUE",
                    help="an entry added to constant/orientationProperties")
    ap.add_argument("--alpha-once", action="store_true",
                    help="also the variant with the phase fraction once per step")
    ap.add_argument("--tolerance", type=float, default=1e-3, help="the force test's")
    ap.add_argument("-o", "--out", type=Path, default=Path("out/outer_iterations"))
    a = ap.parse_args()
    times = a.time or ["0.9"]
    stabs = a.stabilisation or [0.1, 0.01]
    if shutil.which("smcFoam") is None:
        raise SystemExit("smcFoam is not on PATH: source etc/bashrc first")
    env = dict(os.environ)
    a.out.mkdir(parents=True, exist_ok=True)
    rows, curves = [], {}
    print(f"| start (s) | stabilisationIsotropic | phase fraction | F after {a.iterations} its (kN) "
          f"| force test {a.tolerance:g} stops at | its error |")
    print("|---|---|---|---|---|---|")
    for t in times:
        for c in stabs:
            for each in ((True, False) if a.alpha_once else (True,)):
                F = one_step(a.run, t, a.out / "work", a.iterations, c, each, env, a.pimple,
                             a.orientation)
                if len(F) < a.iterations:
                    print(f"| {t} | {c:g} | {'every' if each else 'once'} | diverged after "
                          f"{len(F)} its | | |")
                    continue
                k = window_stop(F, a.tolerance)
                err = F[k - 1] / F[-1] - 1 if k else float("nan")
                rows.append({"time": t, "stabilisationIsotropic": c, "alpha_every_iteration": each,
                             "F_final_kN": F[-1] / 1e3, "stop_iteration": k or "",
                             "stop_error": err})
                curves[(t, c, each)] = F
                print(f"| {t} | {c:g} | {'every' if each else 'once'} | {F[-1] / 1e3:.0f} | "
                      f"{k or 'never'} | {err * 100:+.1f} % |")
    with open(a.out / "outer_iterations.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(times), figsize=(5 * len(times), 4), squeeze=False)
    for ax, t in zip(axes[0], times):
        for (tt, c, each), F in curves.items():
            if tt == t:
                ax.plot(np.arange(1, len(F) + 1), F / 1e3,
                        label=f"stab. {c:g}, phase fraction {'every' if each else 'once'}")
        ax.set(title=f"one step from t = {t} s", xlabel="outer iteration", ylabel="force (kN)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.out / "outer_iterations.png", dpi=120)
    print(f"wrote {a.out}/outer_iterations.csv, outer_iterations.png")


if __name__ == "__main__":
    main()
