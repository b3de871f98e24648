"""smcFoam against the 1D model on the 75 % trial with the same physics in both: mold and
charge at one temperature, so that no thickness average of the temperature separates the
models and only the plug-flow assumption is left (docs/foam.md). One smcFoam run (1 rank,
about a minute) and one 1D run per row; prints the table of docs/foam.md and writes each
comparison figure to OUT/<name>/compare/compare.png.

Run: .venv/bin/python benchmarks/isothermal_75.py [OUT]   (after ./Allrun or ./Alltest, with
the OpenFOAM environment: source etc/openfoam.sh; setup_openfoam; a few minutes)"""

import csv
import sys
from pathlib import Path

from foamsmc.cli import main as foamsmc

CASE = "cases/press_rheometer_75.yaml"
SENSORS = ("P1", "P2", "P3", "P5", "P6", "P7", "P9")
ROWS = ((50, "proportional"), (50, "secant"), (60, "proportional"), (60, "secant"))


def sets(*overrides: str) -> list[str]:
    return [a for o in overrides for a in ("--set", o)]


def main(out: Path) -> None:
    print("| temperature | press sensitivity | switch 3D / 1D (s after contact) | fill 3D / 1D "
          "(s after switch) | peak 3D / 1D (kN) | RMS ΔF (kN) | RMS Δp "
          + ", ".join(SENSORS) + " (bar) | final A_xx 3D / 1D |")
    print("|---|---|---|---|---|---|---|---|")
    for T, sensitivity in ROWS:
        name = f"iso{T}_{sensitivity}"
        physics = [f"process.mold_temperature={T} degC", f"process.initial_temperature={T} degC"]
        d = out / name
        assert foamsmc(["build-case", CASE, "-o", str(d / "foam"), "--overwrite",
                        *sets(*physics, "numerics.foam.processors=1",
                              f"numerics.foam.press_sensitivity={sensitivity}")]) == 0
        assert foamsmc(["run", str(d / "foam"), "-q"]) == 0
        assert foamsmc(["post", str(d / "foam"), "--no-oned"]) == 0
        assert foamsmc(["oned", CASE, "-q", "-o", str(d / "oned"), "--overwrite",
                        *sets(*physics)]) == 0
        assert foamsmc(["compare", str(d / "oned"), str(d / "foam"), "--label", "1D",
                        "--label", "smcFoam", "--case", CASE, "-o", str(d / "compare"),
                        "--overwrite"]) == 0
        one, three = list(csv.DictReader((d / "compare" / "compare.csv").open()))

        def pair(key: str, fmt: str = ".3f") -> str:
            cell = [r.get(key) or "" for r in (three, one)]
            return " / ".join(f"{float(c):{fmt}}" if c else "—" for c in cell)

        rms = ", ".join(f"{float(three[f'RMS dp_{s} (bar)']):.1f}" for s in SENSORS)
        print(f"| {T} °C | {sensitivity} | {pair('switch (s after contact)')} | "
              f"{pair('fill (s after switch)', '.2f')} | {pair('peak force (kN)', '.0f')} | "
              f"{float(three['RMS dF (kN)']):.0f} | {rms} | {pair('final Axx')} |", flush=True)


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "results/isothermal_75"))
