"""The characterization report: every fit on the project's measured data, and the
card's models plotted, in one folder (the main job of ``./Allrun`` until a case
solver runs)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from foamsmc import units
from foamsmc.characterization import compaction, viscosity
from foamsmc.config.material import load_material
from foamsmc.config.summary import describe_material
from foamsmc.errors import InputError

MEASURED = {
    "viscosity": "viscosity_paste_measured.csv",
    "viscosity_curve": "viscosity_paste_paper_fit.csv",
    "compaction": "compaction_trials.csv",
    "compaction_curve": "compaction_interpolation_figure.csv",
}


def characterization_report(data: Path, outdir: Path, card: str = "UPPH-GF-SMC",
                            overrides: list[str] | None = None) -> Path:
    """Fit viscosity and compaction to ``data``/, plot the card's models; returns report.txt."""
    data, outdir = Path(data), Path(outdir)
    missing = [f for f in MEASURED.values() if not (data / f).is_file()]
    if missing:
        raise InputError(f"missing measured data {missing}", file=str(data))
    material = load_material(card, overrides)  # validate everything before writing anything
    steps = [
        ("viscosity", lambda: viscosity.run(data / MEASURED["viscosity"], outdir,
                                            paper_curve=data / MEASURED["viscosity_curve"])),
        ("compaction", lambda: compaction.run(data / MEASURED["compaction"], outdir,
                                              reference=data / MEASURED["compaction_curve"])),
    ]
    sections = [describe_material(material)]
    for name, step in steps:
        print(f"  fit {name} ...", flush=True)
        sections.append(step().report)
    print("  material models figure ...", flush=True)
    _models_figure(material).savefig(outdir / "material_models.png", dpi=150)
    report = outdir / "report.txt"
    report.write_text("\n\n".join(sections) + "\n")
    return report


def _models_figure(m):
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(13, 4), layout="constrained")
    g = np.geomspace(1e-2, 1e2, 200)
    for T in (24.0, 60.0, 100.0, 145.0):
        ax[0].loglog(g, units.to(m.viscosity(g, T + 273.15), "kPa s"), label=f"{T:g} °C")
    ax[0].set(xlabel="shear rate (1/s)", ylabel="viscosity (kPa s)", title="paste viscosity")
    ax[0].legend(fontsize=8)
    E = np.linspace(0.02, -0.26, 300)
    for name in m.compaction.tables:
        eos = m.compaction.model_copy(update={"table": name}).eos()
        ax[1].plot(-E, units.to(eos.pressure_of_strain(E), "bar"), label=name)
    ax[1].set(xlabel="compressive Hencky strain -ln(h/h0)", ylabel="pressure (bar)",
              title="compaction EOS (dotted: end of the table)")
    ax[1].axvline(-m.eos.strain[-1], ls=":", c="gray")
    ax[1].legend(fontsize=8)
    v = np.geomspace(1e-6, 1e-1, 200)
    ax[2].loglog(units.to(v, "mm/s"), -units.to(m.friction.stress(v), "kPa"))
    ax[2].set(xlabel="slip velocity (mm/s)", ylabel="friction stress |tau| (kPa)",
              title=f"mold friction (lambda = {units.to(m.friction.lambda_, 'MN s/m^3'):g} "
                    f"MN s/m³, m = {m.friction.m:g})")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
    return fig
