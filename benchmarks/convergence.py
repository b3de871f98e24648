"""Mesh and time-step convergence of smcFoam on a press-rheometer trial (docs/foam.md).

Each variant is the trial's case with the mesh (cells_x x cells_z, both doubled per
refinement) or the maximum time step changed, run to ``--end-after-switch`` after the switch
(or ``--max-time``). Compared: the switch time, the fill time (the front at the tool's end),
the force and the sensor pressures at fixed times after the switch. With three meshes the
observed order p = ln((f1 - f2)/(f2 - f3))/ln 2 and the Richardson value f0 = f3 + (f3 - f2)/(2^p - 1)
(f3 the finest) give each mesh's estimated error |f - f0|; with two, the difference to the
finer one is reported. Writes OUT/convergence.csv and OUT/convergence.png and prints the table.

Run: .venv/bin/python benchmarks/convergence.py [--case cases/press_rheometer_75.yaml]
         [--mesh 160x6 --mesh 320x12] [--step 5ms --step 2.5ms] [--end-after-switch 2]
         [--max-time T] [-o OUT]
(after ./Allrun or ./Alltest; the 160 x 6 strip of the 75 % trial takes about 2 min on 2 cores
to 2 s after the switch, 320 x 12 about ten times that)"""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

import numpy as np

from foamsmc.cli import main as foamsmc
from foamsmc.config.case import load_case
from foamsmc.foam.post import fill_time, read_press_dat, switch_time

#: times after the switch at which F and the sensors are compared (s)
PROBES = (0.1, 0.3, 0.5, 0.8)
#: times after first contact at which F is compared (before the switch: the same press history)
CONTACT_PROBES = (0.9, 1.1, 1.3)


def sets(*overrides: str) -> list[str]:
    return [a for o in overrides for a in ("--set", o)]


def run(case: str, out: Path, name: str, overrides: list[str]) -> dict[str, float]:
    d = out / name
    if not (d / "postProcessing" / "press.dat").is_file():     # a variant already run is kept
        assert foamsmc(["build-case", case, "-o", str(d), "--overwrite", *sets(*overrides)]) == 0
        try:
            rc = foamsmc(["run", str(d), "-q"])
        except SystemExit as exc:          # a failed or stopped run: compare what it wrote
            rc = exc.code
        if rc != 0:
            print(f"{name}: the run failed (exit {rc}); compared up to its last step")
    p = read_press_dat(d / "postProcessing" / "press.dat")
    c = load_case(d / "case.yaml")
    ts = switch_time(p)
    tf = fill_time(p, c.geometry.tool_length)
    row = {"name": name, "end_s": float(p["t"][-1]), "switch_s": ts if ts is not None else math.nan,
           "fill_after_switch_s": tf - ts if tf is not None and ts is not None else math.nan}
    for tc in CONTACT_PROBES:
        ok = p["t"][-1] >= tc
        row[f"F_kN@t={tc:g}"] = float(np.interp(tc, p["t"], p["F"])) / 1e3 if ok else math.nan
    for dt in PROBES:
        t = (ts or 0.0) + dt
        ok = ts is not None and p["t"][-1] >= t
        row[f"F_kN@{dt:g}"] = float(np.interp(t, p["t"], p["F"])) / 1e3 if ok else math.nan
        for k in p:
            if k.startswith("p_"):
                row[f"{k}_bar@{dt:g}"] = float(np.interp(t, p["t"], p[k])) / 1e5 if ok else math.nan
    return row


def richardson(f: list[float]) -> tuple[float, float]:
    """Observed order and extrapolated value of three values on meshes refined by 2."""
    f1, f2, f3 = f
    if not all(map(math.isfinite, f)) or (f2 - f3) == 0 or (f1 - f2) / (f2 - f3) <= 0:
        return math.nan, math.nan
    p = math.log((f1 - f2) / (f2 - f3)) / math.log(2)
    if p <= 0:                                 # the differences grow: not converging
        return p, math.nan
    return p, f3 + (f3 - f2) / (2 ** p - 1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="cases/press_rheometer_75.yaml")
    ap.add_argument("--mesh", action="append", help="cells_x x cells_z, e.g. 160x6")
    ap.add_argument("--step", action="append", help="max time step in ms (on the first mesh)")
    ap.add_argument("--end-after-switch", type=float, default=2.0, help="s")
    ap.add_argument("--max-time", type=float, help="s (instead of a time after the switch)")
    ap.add_argument("-o", "--out", default="out/convergence")
    a = ap.parse_args()
    out = Path(a.out)
    meshes = a.mesh or ["160x6", "320x12"]
    steps = a.step or ["5"]
    end = ([f"output.end_after_switch={a.end_after_switch} s"] if a.max_time is None
           else [f"output.max_time={a.max_time} s"])
    rows = []
    for m in meshes:
        nx, nz = m.split("x")
        rows.append(run(a.case, out, f"mesh_{m}", [f"numerics.foam.cells_x={nx}",
                                                    f"numerics.foam.cells_z={nz}", *end]))
    nx, nz = meshes[0].split("x")
    for s in steps[1:]:
        rows.append(run(a.case, out, f"mesh_{meshes[0]}_dt{s}ms",
                        [f"numerics.foam.cells_x={nx}", f"numerics.foam.cells_z={nz}",
                         f"numerics.foam.max_delta_t={s} ms", *end]))
    keys = list(rows[0])
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "convergence.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)

    mesh_rows = rows[:len(meshes)]
    print("| quantity | " + " | ".join(r["name"] for r in rows)
          + (" | observed order | Richardson | error of each mesh |" if len(mesh_rows) == 3
             else " | finer − coarser |"))
    print("|---" * (len(rows) + (4 if len(mesh_rows) == 3 else 2)) + "|")
    for k in keys[2:]:                          # not the name and the end time
        vals = [r[k] for r in rows]
        line = f"| {k} | " + " | ".join(f"{v:.4g}" for v in vals)
        if len(mesh_rows) == 3:
            p, f0 = richardson([r[k] for r in mesh_rows])
            errs = ", ".join(f"{abs(r[k] - f0):.3g}" for r in mesh_rows) if math.isfinite(f0) else "—"
            line += f" | {p:.2f} | {f0:.4g} | {errs} |"
        elif len(mesh_rows) == 2:
            line += f" | {mesh_rows[1][k] - mesh_rows[0][k]:+.3g} |"
        print(line)

    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.2))
    for r in rows:
        d = out / r["name"]
        p = read_press_dat(d / "postProcessing" / "press.dat")
        ax1.plot(p["t"], p["F"] / 1e3, label=r["name"], lw=1)
        for k in p:
            if k.startswith("p_"):
                ax2.plot(p["t"], p[k] / 1e5, lw=0.8, color=ax1.lines[-1].get_color())
    ax1.set(xlabel="time after first contact (s)", ylabel="press force (kN)", title="force")
    ax2.set(xlabel="time after first contact (s)", ylabel="mold pressure (bar)",
            title="sensor pressures (one colour per variant)")
    ax1.legend(fontsize=8)
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "convergence.png", dpi=130)
    print(f"wrote {out / 'convergence.csv'}, {out / 'convergence.png'}")


if __name__ == "__main__":
    main()
