"""Cost per time step of smcFoam against stock interFoam on the same mesh, schemes and
iteration counts.  Run (after ./Alltest or ./Allrun, which build smcFoam):

    .venv/bin/python benchmarks/smcfoam_vs_interfoam.py [--cells-x 160] [--cells-z 6]
        [--steps 100] [--outer 1 2 3] [--correctors 2] [--repeat 3]      (about 2 minutes)

The smcFoam case is press_rheometer_75 from `foamsmc build-case` (the default 2D strip,
6 cells through the gap) with a fixed time step of 1 ms and a fixed number of outer
iterations and pressure correctors per step (force_tolerance 0): both solvers then do the
same number of momentum and pressure solves.  The interFoam case is a copy of it with stock
conditions: slip molds, the charge pushed from the closed end at the front speed of the
squeeze (interFoam cannot move the mold), interFoam's open outlet as the vent, a Newtonian
SMC and interFoam's name of the explicit viscous term.  Stock interFoam needs 2 pressure
correctors and fails with more than about 3 outer iterations on this problem (its MULES
correction drives alpha out of bounds in the first step), hence the counts swept here;
smcFoam usually takes 15 to 45.

smcFoam's own work on top of interFoam's: per time step the mold motion (movePoints), the
flux correction after it (correctPhi: one pcorr solve), the press force and sensor pressures;
per outer iteration the energy equation, the Cross-WLF viscosity, powerLawSlip and the force
for the convergence test.  It advects alpha once per step (interFoam in every outer
iteration).  A straight line through the times per step against the outer count separates a
fixed cost per step from a cost per outer iteration.

The runs alternate (smcFoam, interFoam, smcFoam, ...) in one run of this script; each figure
is the mean ExecutionTime per step after the first 5 steps.  Prints markdown for
docs/benchmarks.md.
"""

import argparse
import os
import platform
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from foamsmc.config.case import load_case
from foamsmc.foam import build_case
from foamsmc.foam.run import prepare_case

ROOT = Path(__file__).resolve().parent.parent
SKIP = 5          # start-up steps left out of the mean
# Stock interFoam diverges with the paste viscosity (its PISO coupling, no SIMPLEC across the
# gap: the finding that made smcFoam iterate); it gets a thinner liquid, same solves per step.
INTER_NU = 1e-2   # m^2/s


def smc_case(outdir: Path, cells_x: int, cells_z: int, steps: int, outer: int,
             correctors: int) -> Path:
    dt = 1e-3
    case = load_case(ROOT / "cases/press_rheometer_75.yaml", [
        f"numerics.foam.cells_x={cells_x}", f"numerics.foam.cells_z={cells_z}",
        f"numerics.foam.delta_t={dt} s", f"numerics.foam.max_delta_t={dt} s",
        "numerics.foam.force_tolerance=0", f"numerics.foam.outer_correctors={outer}",
        f"output.max_time={steps * dt} s", f"numerics.foam.write_interval={steps * dt} s"])
    d = build_case(case, outdir / "smcFoam")
    _sub(d / "system/controlDict", r"adjustTimeStep\s+\w+;", "adjustTimeStep  no;")
    _sub(d / "system/fvSolution", r"nCorrectors\s+\d+;", f"nCorrectors         {correctors};")
    prepare_case(d)
    return d


def inter_case(smc: Path, outdir: Path) -> Path:
    """A copy of the smcFoam case that stock interFoam runs."""
    d = outdir / "interFoam"
    shutil.copytree(smc, d)
    case = load_case(smc / "case.yaml")
    v, g = case.material.viscosity, case.geometry
    _sub(d / "system/controlDict", r"application\s+\w+;", "application     interFoam;")
    _sub(d / "constant/transportProperties", r"transportModel\s+crossWLF;",
         f"transportModel  Newtonian;\n    nu              {INTER_NU};")
    u_front = 1e-3 * g.stack_length / g.stack_height      # X |hdot|/h at first contact
    U = (d / "0/U").read_text()
    U = re.sub(r"type\s+powerLawSlip;[^}]*", "type            slip;\n    ", U)
    U = re.sub(r"(closedEnd\s*\{)[^}]*\}",
               rf"\1 type fixedValue; value uniform ({u_front} 0 0); }}", U)
    U = re.sub(r"(\n    vent[^{]*\{)[^}]*\}",
               r"\1 type pressureInletOutletVelocity; value uniform (0 0 0); }", U)
    (d / "0/U").write_text(U)
    p = (d / "0/p_rgh").read_text()
    p = re.sub(r"(\n    vent[^{]*\{)[^}]*\}", r"\1 type totalPressure; p0 uniform 0; value uniform 0; }", p)
    (d / "0/p_rgh").write_text(p)
    (d / "constant/turbulenceProperties").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object turbulenceProperties; }\n"
        "simulationType laminar;\n")
    s = (d / "system/fvSchemes").read_text()
    s = s.replace("div((mu*dev2(T(grad(U)))))", "div(((rho*nuEff)*dev2(T(grad(U)))))")
    (d / "system/fvSchemes").write_text(s)
    return d


def _sub(path: Path, pattern: str, repl: str) -> None:
    s = path.read_text()
    s2, n = re.subn(pattern, repl, s)
    assert n == 1, f"{path}: {pattern} not found"
    path.write_text(s2)


def run(d: Path, app: str) -> tuple[np.ndarray, int]:
    """Execution time per step (s) and outer iterations of one run from a clean start."""
    for t in d.iterdir():
        if re.fullmatch(r"[0-9.e+-]+", t.name) and t.name != "0":
            shutil.rmtree(t)
    shutil.rmtree(d / "postProcessing", ignore_errors=True)
    log = d / f"log.{app}"
    with log.open("w") as fh:
        rc = subprocess.run([app], cwd=d, stdout=fh, stderr=subprocess.STDOUT).returncode
    text = log.read_text()
    if rc != 0:
        raise SystemExit(f"{app} failed in {d}:\n" + "\n".join(text.splitlines()[-25:]))
    times = np.array([float(x) for x in re.findall(r"^ExecutionTime = ([0-9.eE+-]+) s", text, re.M)])
    outer = len(re.findall(r"Solving for Ux", text))     # one momentum solve per outer iteration
    return np.diff(times)[SKIP:], outer


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells-x", type=int, default=160)
    ap.add_argument("--cells-z", type=int, default=6)
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--outer", type=int, nargs="+", default=[1, 2, 3],
                    help="outer iterations per step (one pair of runs each)")
    ap.add_argument("--correctors", type=int, default=2, help="pressure correctors per outer")
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    if not shutil.which("smcFoam"):
        raise SystemExit("smcFoam is not on PATH: source etc/openfoam.sh; setup_openfoam "
                         "(./Alltest or ./Allrun build it)")
    apps = ("interFoam", "smcFoam")
    per = {app: [] for app in apps}           # mean s per step, one entry per outer count
    with tempfile.TemporaryDirectory() as tmp:
        for n_outer in a.outer:
            base = Path(tmp) / f"outer{n_outer}"
            smc = smc_case(base, a.cells_x, a.cells_z, a.steps, n_outer, a.correctors)
            dirs = {"smcFoam": smc, "interFoam": inter_case(smc, base)}
            runs = {app: [] for app in apps}
            for _ in range(a.repeat):
                for app in ("smcFoam", "interFoam"):
                    dt, n = run(dirs[app], app)
                    if n != n_outer * (a.steps + 1) and n != n_outer * a.steps:
                        raise SystemExit(f"{app}: {n} outer iterations, expected "
                                         f"{n_outer} per step")
                    runs[app].append(dt.mean())
            for app in apps:
                per[app].append(float(np.mean(runs[app])))
    cells = a.cells_x * a.cells_z
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; "
          f"{cells} cells, {a.steps} steps of 1 ms, {a.correctors} pressure correctors per "
          f"outer iteration, serial, mean of {a.repeat} runs\n")
    print("| outer iterations per step | interFoam (ms per step) | smcFoam (ms per step) | ratio |")
    print("|---|---|---|---|")
    for k, n_outer in enumerate(a.outer):
        i, s = per["interFoam"][k] * 1e3, per["smcFoam"][k] * 1e3
        print(f"| {n_outer} | {i:.1f} | {s:.1f} | {s / i:.2f} |")
    if len(a.outer) >= 2:
        fit = {app: np.polyfit(a.outer, np.array(per[app]) * 1e3, 1) for app in apps}
        print("\n| fit: time per step = fixed + n_outer x per-iteration | fixed (ms) | "
              "per outer iteration (ms) |")
        print("|---|---|---|")
        for app in apps:
            print(f"| {app} | {fit[app][1]:.1f} | {fit[app][0]:.2f} |")
        print(f"\nper outer iteration smcFoam / interFoam: {fit['smcFoam'][0] / fit['interFoam'][0]:.2f}")


if __name__ == "__main__":
    main()
