"""`foamsmc study`: a parameter study of one case, by the 1D model or smcFoam.

Every combination of the ``--vary key=v1,v2,...`` values (each a ``--set`` override, validated
before anything runs) is one run in OUT/runs/<name>/; a run whose results are there already is
not run again, so a stopped study resumes. The runs are then compared (foamsmc.compare): one
overlay figure (study.png) and one table (study.csv: the varied values, switch and fill
times, peak and final force, final A_xx, RMS differences against the first run).
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass
from pathlib import Path

from foamsmc.errors import InputError


@dataclass(frozen=True)
class Variant:
    """One run of a study: its overrides (key, value) and its folder name."""
    overrides: tuple[tuple[str, str], ...]

    @property
    def name(self) -> str:
        parts = [f"{k.rsplit('.', 1)[-1]}-{v}" for k, v in self.overrides]
        return re.sub(r"[^A-Za-z0-9_.-]+", "", "_".join(parts).replace(" ", "")) or "base"

    @property
    def sets(self) -> list[str]:
        return [f"{k}={v}" for k, v in self.overrides]


def split_values(text: str) -> list[str]:
    """``v1,v2,...`` split at the commas outside brackets (a value may be a list)."""
    out, depth, cur = [], 0, ""
    for ch in text:
        depth += (ch in "[{(") - (ch in "]})")
        if ch == "," and depth == 0:
            out.append(cur.strip())
            cur = ""
        else:
            cur += ch
    out.append(cur.strip())
    return [v for v in out if v]


#: The most runs one study may hold (foamsmc study --vary): the combinations multiply.
MAX_RUNS = 1000


def variants(vary: list[str], max_runs: int | None = MAX_RUNS) -> list[Variant]:
    """The combinations of ``key=v1,v2,...`` items, the first key varying slowest (at most
    ``max_runs`` of them: refused before they are made)."""
    axes = []
    for item in vary:
        key, sep, values = item.partition("=")
        if not sep or not key.strip() or not split_values(values):
            raise InputError(f"--vary {item!r}: expected key=value1,value2,... (e.g. "
                             "process.mold_temperature='140 degC,150 degC')", key="--vary")
        axes.append([(key.strip(), v) for v in split_values(values)])
    if len({k for k, _ in (a[0] for a in axes)}) != len(axes):
        raise InputError("a key is given to --vary twice", key="--vary")
    count = 1
    for a in axes:
        count *= len(a)
    if max_runs is not None and count > max_runs:
        raise InputError(f"{' x '.join(str(len(a)) for a in axes)} = {count} combinations: "
                         f"expected at most {max_runs} runs in one study (split it)",
                         key="--vary")
    out = [Variant(tuple(c)) for c in itertools.product(*axes)]
    names = [v.name for v in out]
    if len(set(names)) != len(names):
        raise InputError("two combinations give the same run name; give values that differ "
                         "in letters or digits", key="--vary")
    return out


def run_study(case_file: str | Path, vary: list[str], out: Path, solver: str = "oned",
              overrides: list[str] | None = None, progress=print,
              max_runs: int | None = MAX_RUNS) -> Path:
    """Run (or resume) the study into ``out``; returns study.csv's path.

    Everything is checked before the first run: the values (every case validated), their
    number (at most ``max_runs``), the study folder and every run folder (not under a file,
    writable, not holding the case file: foamsmc.outputs.check_location).
    """
    from foamsmc.config.case import load_case
    from foamsmc.outputs import check_location

    if solver not in ("oned", "foam"):
        raise InputError(f"--solver {solver!r}: expected oned or foam", key="--solver")
    base = list(overrides or [])
    runs = variants(vary, max_runs)
    cases = [load_case(case_file, base + v.sets) for v in runs]     # all checked first
    out = Path(out)
    inputs = [Path(case_file)]
    check_location(out, inputs=inputs, files=["study.csv", "study.png", "runs"])
    for v in runs:
        d = out / "runs" / v.name
        series = (d if solver == "oned" else d / "results") / "timeseries.csv"
        if not series.is_file():
            check_location(d, inputs=inputs, key="-o/--output (a run's folder)")
    out.mkdir(parents=True, exist_ok=True)
    folders = []
    for i, (v, case) in enumerate(zip(runs, cases), 1):
        d = out / "runs" / v.name
        series = (d if solver == "oned" else d / "results") / "timeseries.csv"
        folders.append(series.parent)
        if series.is_file():
            progress(f"[{i}/{len(runs)}] {v.name}: done before, kept")
            continue
        progress(f"[{i}/{len(runs)}] {v.name}: {' '.join(v.sets)}")
        if solver == "oned":
            _run_oned(case, d)
        else:
            _run_foam(case, d)
    return _table(out, runs, folders, cases[0])


def _run_oned(case, d: Path) -> None:
    from foamsmc.oned import output, run
    from foamsmc.outputs import Outputs
    target = Outputs(d, overwrite=True, key="-o/--output (a run's folder)")
    result = run(case, progress=False)
    with target.writing() as tmp:
        output.write(result, tmp)


def _run_foam(case, d: Path) -> None:
    from foamsmc.foam import build_case, post_case, run_case
    if not (d / "case.yaml").is_file():
        build_case(case, d, overwrite=True)
    run_case(d, resume=(d / "postProcessing" / "press.dat").is_file(), progress=False)
    post_case(d)


def _table(out: Path, runs: list[Variant], folders: list[Path], case) -> Path:
    """study.png, the runs in one figure, and study.csv, the varied values beside each run's
    metrics (foamsmc.compare)."""
    from foamsmc import compare, plots

    names = [v.name for v in runs]
    frames = compare.load_runs(folders)
    plots.save(plots.results_figure(list(zip(names, frames)), case), out / "study.png")
    keys, rows = compare.table(frames, names, case)
    varied = [k for k, _ in runs[0].overrides]
    for v, r in zip(runs, rows):
        r.update(v.overrides)
    path = out / "study.csv"
    compare.write_table(path, keys[:1] + varied + keys[1:], rows)
    return path
