"""Cost per time step of smcFoam against stock interFoam on the same mesh, schemes and
iteration counts.  Run (after ./Alltest or ./Allrun, which build smcFoam):

    .venv/bin/python benchmarks/smcfoam_vs_interfoam.py [--cells-x 160] [--cells-z 6] [--steps 30]

The smcFoam case is press_rheometer_75 from `foamsmc build-case` (the default 2D strip,
6 cells through the gap), with a fixed time step of 1 ms and a fixed number of outer
iterations per step (force_tolerance 0, outer_correctors 20): both solvers then do the same
number of momentum, pressure and alpha solves.  The interFoam case is a copy of it with
stock conditions (slip molds, the charge pushed from the closed end at the front speed of the
squeeze, since interFoam cannot move the mold), a Newtonian SMC and interFoam's name of the
explicit viscous term.  smcFoam's own work on top: mold motion and correctPhi, the
energy equation, the Cross-WLF viscosity, powerLawSlip and the press force every outer
iteration.

The two runs alternate (smcFoam, interFoam, smcFoam, interFoam) in one run of this script;
the ratio is taken of the mean ExecutionTime per step after the first 5 steps.  Prints a
markdown table for docs/benchmarks.md.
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


def smc_case(outdir: Path, cells_x: int, cells_z: int, steps: int) -> Path:
    dt = 1e-3
    case = load_case(ROOT / "cases/press_rheometer_75.yaml", [
        f"numerics.foam.cells_x={cells_x}", f"numerics.foam.cells_z={cells_z}",
        f"numerics.foam.delta_t={dt} s", f"numerics.foam.max_delta_t={dt} s",
        "numerics.foam.force_tolerance=0", "numerics.foam.outer_correctors=20",
        f"output.max_time={steps * dt} s", f"numerics.foam.write_interval={steps * dt} s"])
    d = build_case(case, outdir / "smcFoam")
    _sub(d / "system/controlDict", r"adjustTimeStep\s+\w+;", "adjustTimeStep  no;")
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
         f"transportModel  Newtonian;\n    nu              {v.D1 / 2 / case.material.density};")
    u_front = 1e-3 * g.stack_length / g.stack_height      # X |hdot|/h at first contact
    U = (d / "0/U").read_text()
    U = re.sub(r"type\s+powerLawSlip;[^}]*", "type            slip;\n    ", U)
    U = re.sub(r"(closedEnd\s*\{)[^}]*\}",
               rf"\1 type fixedValue; value uniform ({u_front} 0 0); }}", U)
    (d / "0/U").write_text(U)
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
        subprocess.run([app], cwd=d, stdout=fh, stderr=subprocess.STDOUT, check=True)
    text = log.read_text()
    times = np.array([float(x) for x in re.findall(r"^ExecutionTime = ([0-9.eE+-]+) s", text, re.M)])
    outer = len(re.findall(r"^PIMPLE: iteration", text, re.M))
    return np.diff(times)[SKIP:], outer


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells-x", type=int, default=160)
    ap.add_argument("--cells-z", type=int, default=6)
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--repeat", type=int, default=2)
    a = ap.parse_args()
    if not shutil.which("smcFoam"):
        raise SystemExit("smcFoam is not on PATH: source etc/openfoam.sh; setup_openfoam "
                         "(./Alltest or ./Allrun build it)")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        smc = smc_case(tmp, a.cells_x, a.cells_z, a.steps)
        inter = inter_case(smc, tmp)
        per = {"smcFoam": [], "interFoam": []}
        outer = {}
        for _ in range(a.repeat):
            for app, d in (("smcFoam", smc), ("interFoam", inter)):
                dt, n = run(d, app)
                per[app].append(dt.mean())
                outer[app] = n
    m = {k: float(np.mean(v)) for k, v in per.items()}
    cells = a.cells_x * a.cells_z
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; "
          f"{cells} cells, {a.steps} steps of 1 ms, 20 outer iterations each, serial\n")
    print("| solver | time per step (ms) | outer iterations in the run | time per outer iteration (ms) |")
    print("|---|---|---|---|")
    for k in ("interFoam", "smcFoam"):
        print(f"| {k} | {m[k] * 1e3:.1f} | {outer[k]} | {m[k] * 1e3 / 20:.2f} |")
    print(f"\nratio smcFoam / interFoam: {m['smcFoam'] / m['interFoam']:.2f} "
          f"(runs: {', '.join(f'{x * 1e3:.1f}' for x in per['smcFoam'])} ms against "
          f"{', '.join(f'{x * 1e3:.1f}' for x in per['interFoam'])} ms)")


if __name__ == "__main__":
    main()
