"""`foamsmc study`: a parameter study of one case, by the 1D model or smcFoam.

Every combination of the ``--vary key=v1,v2,...`` values (each a ``--set`` override, validated
before anything runs) is one run in OUT/runs/<name>/; a run whose results are there already is
not run again, so a stopped study resumes (a folder foamsmc did not write, or a run of other
settings than the case now gives, is refused rather than replaced). The runs are then
compared (foamsmc.compare): one overlay figure (study.png) and one table (study.csv: the varied values, switch and fill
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
    seen = set()
    for a in axes:
        if a[0][0] in seen:
            raise InputError(f"{a[0][0]!r} is given to --vary twice: expected each key once, "
                             "with all its values (e.g. --vary "
                             f"\"{a[0][0]}=v1,v2,v3\")", key="--vary")
        seen.add(a[0][0])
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
    writable, not holding the case file: foamsmc.outputs.check_location). An existing study
    folder must be foamsmc's (its .foamsmc-results marker) or empty; an existing run folder
    must hold a finished run of foamsmc's (or, for smcFoam, a case it built, resumed) run with
    the same settings as the case gives now (the run's case.yaml): anything else is refused,
    never replaced.
    """
    from foamsmc.config.case import load_case
    from foamsmc.outputs import MARK, check_location

    if solver not in ("oned", "foam"):
        raise InputError(f"--solver {solver!r}: expected oned or foam", key="--solver")
    base = list(overrides or [])
    runs = variants(vary, max_runs)
    cases = [load_case(case_file, base + v.sets) for v in runs]     # all checked first
    out = Path(out)
    inputs = [Path(case_file)]
    check_location(out, inputs=inputs, files=["study.csv", "study.png", "runs"])
    done = []
    for v, case in zip(runs, cases):
        d = out / "runs" / v.name
        finished = _finished(d, solver)
        if not finished:
            check_location(d, inputs=inputs, key="-o/--output (a run's folder)")
            if d.is_dir() and any(d.iterdir()) and not (
                    solver == "foam" and _built(d)):
                raise InputError(
                    f"holds {_entries(d)} but is not a finished run of this study (no "
                    f"{_finished_what(solver)}): foamsmc does not replace it; move it away or "
                    "give another -o/--output", file=str(d), key="-o/--output (a run's folder)")
        if d.is_dir() and (d / "case.yaml").is_file():
            differ = _differs(d / "case.yaml", case)
            if differ:
                raise InputError(
                    f"was run with other settings than the case gives now ({differ}); remove "
                    "this run's folder to run it again, or give another -o/--output",
                    file=str(d), key="-o/--output (a run's folder)")
        done.append(finished)
    _check_study_folder(out, solver)         # (after the runs': a run's folder is named)
    out.mkdir(parents=True, exist_ok=True)
    if not (out / MARK).is_file():
        (out / MARK).write_text("a study written by foamsmc; foamsmc study resumes it\n")
    folders = []
    for i, (v, case, finished) in enumerate(zip(runs, cases, done), 1):
        d = out / "runs" / v.name
        series = (d if solver == "oned" else d / "results") / "timeseries.csv"
        folders.append(series.parent)
        if finished:
            kept = "" if (d / "case.yaml").is_file() else (
                " (its settings were not recorded: it may be of an earlier case)")
            progress(f"[{i}/{len(runs)}] {v.name}: done before, kept{kept}")
            continue
        progress(f"[{i}/{len(runs)}] {v.name}: {' '.join(v.sets)}")
        if solver == "oned":
            _run_oned(case, d)
        else:
            _run_foam(case, d)
    return _table(out, runs, folders, cases[0])


STUDY_FILES = ("study.csv", "study.png", "runs")


def _entries(d: Path, most: int = 3) -> str:
    names = sorted(p.name for p in d.iterdir())
    return ", ".join(names[:most]) + (f" and {len(names) - most} more" if len(names) > most
                                      else "")


def _finished_what(solver: str) -> str:
    from foamsmc.outputs import MARK
    return (f"{MARK} marker and timeseries.csv" if solver == "oned"
            else "case.yaml and results/timeseries.csv")


def _built(d: Path) -> bool:
    """A case folder foamsmc built (build-case): a stopped smcFoam run resumes in it."""
    return (d / "case.yaml").is_file() or (d / "system" / "controlDict").is_file()


def _finished(d: Path, solver: str) -> bool:
    """A run's folder holding a finished result foamsmc wrote."""
    from foamsmc.outputs import MARK
    if solver == "oned":
        return (d / MARK).is_file() and (d / "timeseries.csv").is_file()
    return _built(d) and (d / "results" / "timeseries.csv").is_file()


def _check_study_folder(out: Path, solver: str) -> None:
    """An existing study folder is resumed only when foamsmc wrote it (its marker, or, from
    before the marker, nothing but study.csv, study.png and runs/ of finished runs); an
    empty folder is used; anything else is the user's and refused."""
    from foamsmc.outputs import MARK
    if not out.is_dir() or (out / MARK).is_file():
        return
    entries = list(out.iterdir())
    if not entries:
        return
    runs = out / "runs"
    legacy = (all(p.name in STUDY_FILES for p in entries) and runs.is_dir()
              and any(runs.iterdir())
              and all(_finished(p, solver) for p in runs.iterdir()))
    if not legacy:
        raise InputError(f"holds {_entries(out)} and is not a study folder foamsmc wrote (no "
                         f"{MARK} marker): foamsmc does not write into it; give a new or empty "
                         "folder", file=str(out), key="-o/--output")


def _settings(data) -> dict:
    """A case's resolved settings, comparable: YAML round trip, the orientation file (copied
    into a built case under its own name) reduced to whether there is one."""
    import yaml
    data = yaml.safe_load(yaml.safe_dump(data)) if data is not None else {}
    fibers = data.get("fibers") if isinstance(data, dict) else None
    if isinstance(fibers, dict) and fibers.get("initial_orientation") not in (
            None, "planar_isotropic"):
        fibers["initial_orientation"] = "(a file)"
    return data if isinstance(data, dict) else {}


def _first_difference(a, b, key: str = "") -> str | None:
    if isinstance(a, dict) and isinstance(b, dict):
        for k in list(a) + [k for k in b if k not in a]:
            sub = f"{key}.{k}" if key else str(k)
            if k not in a or k not in b:
                return sub
            hit = _first_difference(a[k], b[k], sub)
            if hit:
                return hit
        return None
    return None if a == b else (key or "the case")


def _differs(stored: Path, case) -> str | None:
    """Where the run's stored case (its case.yaml) and ``case`` differ: 'key KEY: OLD, now
    NEW', or None when they are the same."""
    import yaml

    from foamsmc.config.case import case_document
    try:
        old = _settings(yaml.safe_load(stored.read_text()))
    except (OSError, yaml.YAMLError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot be read ({exc}); remove this run's folder to run it again",
                         file=str(stored)) from None
    new = _settings(case_document(case))
    key = _first_difference(old, new)
    if key is None:
        return None

    def at(d, k):
        for part in k.split("."):
            d = d.get(part, "(none)") if isinstance(d, dict) else "(none)"
        return d
    text = lambda v: repr(v) if len(repr(v)) <= 60 else repr(v)[:57] + "..."
    return f"key {key}: {text(at(old, key))} then, {text(at(new, key))} now"


def _run_oned(case, d: Path) -> None:
    from foamsmc.oned import output, run
    from foamsmc.outputs import Outputs
    target = Outputs(d, overwrite=True, key="-o/--output (a run's folder)")
    from foamsmc.config.case import write_case
    result = run(case, progress=False)
    with target.writing() as tmp:
        output.write(result, tmp)
        write_case(case, tmp / "case.yaml")      # its settings, compared when resumed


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
