"""smcFoam against the 1D model on the paper's two trials, real and isothermal (docs/foam.md).

For each trial and physics: the smcFoam case through the hold (the case's mesh, 2 ranks), the
1D model of the same overrides and `foamsmc compare`; isothermal: mold and charge at one
temperature, so that the two models solve the same physics and only the plug-flow assumption
separates them. A variant already run in OUT is read, not run again. Prints the table of
docs/foam.md; the figures go to OUT/<name>/compare/compare.png.

Run: .venv/bin/python benchmarks/trials.py [-o OUT] [--isothermal 50]
(after ./Allrun or ./Alltest; about 6 minutes per smcFoam run on 2 cores)"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

from foamsmc.cli import main as foamsmc
from foamsmc.config.case import load_case
from foamsmc.foam.post import force_hold, read_press_dat

TRIALS = ("cases/press_rheometer_75.yaml", "cases/press_rheometer_25.yaml")
SENSORS = ("P1", "P2", "P3", "P5", "P6", "P7", "P9")


def sets(*overrides: str) -> list[str]:
    return [a for o in overrides for a in ("--set", o)]


def variant(case: str, out: Path, physics: list[str]) -> dict[str, str]:
    d = out
    if not (d / "foam" / "results" / "timeseries.csv").is_file():
        assert foamsmc(["build-case", case, "-o", str(d / "foam"), "--overwrite",
                        *sets(*physics)]) == 0
        if foamsmc(["run", str(d / "foam"), "-q"]) != 0:
            print(f"{d}: the smcFoam run failed; compared up to its last step")
        assert foamsmc(["post", str(d / "foam"), "--no-oned"]) == 0
    if not (d / "oned" / "timeseries.csv").is_file():
        assert foamsmc(["oned", case, "-q", "-o", str(d / "oned"), *sets(*physics)]) == 0
    assert foamsmc(["compare", str(d / "oned"), str(d / "foam"), "--label", "1D",
                    "--label", "smcFoam", "--case", case, "-o", str(d / "compare"),
                    "--overwrite"]) == 0
    with open(d / "compare" / "compare.csv") as fh:
        runs = {r["run"]: r for r in csv.DictReader(fh)}
    c = load_case(d / "foam" / "case.yaml")
    hold = force_hold(read_press_dat(d / "foam" / "postProcessing" / "press.dat"),
                      c.press.max_force, c.press.control_period)
    runs["hold"] = f"{hold['rms'] * 100:.2f} / {hold['max'] * 100:.1f}" if hold else "—"
    return runs


def num(text: str) -> str:
    return f"{float(text):.3g}" if text else "—"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--out", default="out/trials")
    ap.add_argument("--isothermal", type=float, default=50.0, help="degC")
    a = ap.parse_args()
    T = a.isothermal
    iso = [f"process.mold_temperature={T:g} degC", f"process.initial_temperature={T:g} degC"]
    print("| trial | physics | switch 3D / 1D (s after contact) | fill 3D / 1D (s after switch) "
          "| \\|F/F_max − 1\\| RMS / max after the switch (%) | RMS Δp " + ", ".join(SENSORS)
          + " (bar) | final A_xx 3D / 1D |")
    print("|---|---|---|---|---|---|---|")
    for case in TRIALS:
        trial = Path(case).stem.rsplit("_", 1)[-1] + " %"
        for name, physics in (("real", []), (f"isothermal {T:g} °C", iso)):
            tag = f"{Path(case).stem}_{'real' if not physics else f'iso{T:g}'}"
            r = variant(case, Path(a.out) / tag, physics)

            smc, oned = r["smcFoam"], r["1D"]

            def pair(key):
                return f"{num(smc.get(key, ''))} / {num(oned.get(key, ''))}"
            dp = ", ".join(num(smc.get(f"RMS dp_{s} (bar)", "")) for s in SENSORS)
            print(f"| {trial} | {name} | {pair('switch (s after contact)')} | "
                  f"{pair('fill (s after switch)')} | {r['hold']} | {dp} | {pair('final Axx')} |")


if __name__ == "__main__":
    main()
