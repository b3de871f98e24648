"""The three press controllers on the 75 % trial at several control periods: how much each
depends on the period (the time step of force control).
Run: .venv/bin/python benchmarks/press_controllers.py   (a few minutes)"""

import numpy as np

from foamsmc.config.case import load_case
from foamsmc.oned import run

PERIODS_MS = (1, 2, 5, 10, 20)


def main():
    print("| controller | period (ms) | peak force (kN) | force range after switch (kN) | "
          "closing speed range (mm/s) | fill after switch (s) |")
    print("|---|---|---|---|---|---|")
    for ctl in ("exact", "pi", "pi_paper"):
        for ms in PERIODS_MS:
            case = load_case("cases/press_rheometer_75.yaml",
                             [f"press.controller={ctl}", f"press.control_period={ms} ms",
                              "output.end_after_switch=3 s"])
            try:
                r = run(case, progress=False)
            except RuntimeError as exc:
                print(f"| {ctl} | {ms} | failed: {exc} | | | |")
                continue
            t, F, hd = r.series("t"), r.series("F") / 1e3, r.series("hdot") * 1e3
            a = t >= r.t_switch
            fill = f"{r.t_fill - r.t_switch:.3f}" if r.t_fill else "not filled"
            print(f"| {ctl} | {ms} | {F.max():.0f} | {F[a].min():.0f} to {F[a].max():.0f} | "
                  f"{hd[a].min():.2f} to {hd[a].max():.2f} | {fill} |")


if __name__ == "__main__":
    main()
