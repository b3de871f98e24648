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

from foamsmc.errors import InputError  # noqa: E402


def check_fragment(fragment: dict, files) -> None:
    """Every fitted value of a card fragment within the material card's own bounds
    (foamsmc.config.material: n in (0, 1], m in (0, 2], a finite positive conductivity of at
    most 1000 W/(m K), a monotonic EOS table, ...), checked before anything is written: a fit
    that runs outside them was not determined by its data. ``files``: the data, for the
    message (a path or a list of paths)."""
    import pydantic

    from foamsmc.config import material as card
    models = {"viscosity": card.Viscosity, "compaction": card.Compaction,
              "friction": card.Friction, "thermal": card.Thermal}
    where = _where(files)
    for section, values in fragment.items():
        try:
            models[section].model_validate(values)
        except pydantic.ValidationError as exc:
            e = exc.errors()[0]
            key = ".".join([section, *map(str, e["loc"])])
            msg = e["msg"].removeprefix("Value error, ")
            raise InputError(f"the fit gives {key} = {e.get('input')!r}, which a material card "
                             f"refuses ({msg}): the data do not determine it; nothing was "
                             "written", file=where) from None


def _where(files) -> str | None:
    if files is None or isinstance(files, (str, Path)):
        return None if files is None else str(files)
    return ", ".join(map(str, files))


def undetermined(what: str, files) -> InputError:
    """The InputError of data that cannot determine ``what`` (nothing is written); ``files``:
    the data (a path, a list of them, or None)."""
    return InputError(f"{what}; nothing was written", file=_where(files))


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
