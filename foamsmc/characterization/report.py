"""What every characterization fit returns and how it is written."""

from __future__ import annotations

import dataclasses
import os
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402


@dataclasses.dataclass
class FitResult:
    """Outcome of one fit.

    name:       short name, used for the file names (``<name>_fit.yaml`` ...)
    parameters: fitted values in SI units (floats, or arrays for tables)
    fragment:   the material-card fragment, values written with units (YAML-ready)
    report:     a short plain-text report (what was fitted, how well, against what)
    figure:     a matplotlib figure like the paper's
    """

    name: str
    parameters: dict
    fragment: dict
    report: str
    figure: "plt.Figure"

    def write(self, outdir: str | Path) -> list[Path]:
        """Write fragment, figure and report into ``outdir``; all three or none."""
        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        targets = {
            outdir / f"{self.name}_fit.yaml": lambda p: p.write_text(
                f"# material-card fragment from `foamsmc fit {self.name}`\n"
                + yaml.safe_dump(self.fragment, sort_keys=False, allow_unicode=True)),
            outdir / f"{self.name}_fit.txt": lambda p: p.write_text(self.report.rstrip() + "\n"),
            outdir / f"{self.name}_fit.png": lambda p: self.figure.savefig(p, dpi=150, format="png"),
        }
        staged = []
        try:  # stage into temporaries, then rename: a failure leaves nothing half-written
            for final, write in targets.items():
                fd, tmp = tempfile.mkstemp(dir=outdir, prefix=f".{final.name}.")
                os.close(fd)
                write(Path(tmp))
                staged.append((Path(tmp), final))
        except BaseException:
            for tmp, _ in staged:
                tmp.unlink(missing_ok=True)
            raise
        for tmp, final in staged:
            tmp.replace(final)
        plt.close(self.figure)
        return [final for _, final in staged]
