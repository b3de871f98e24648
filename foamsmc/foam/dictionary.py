"""Reading a case folder's own files in one place: the case it was built from (case.yaml) and
its OpenFOAM dictionaries (controlDict, pressProperties, decomposeParDict), the latter through
PyFoam's parser of the OpenFOAM format (``#sinclude``, lists, sub-dictionaries); a file that
does not parse, a missing entry or one that is not what is expected is an InputError naming
the file and the key."""

from __future__ import annotations

from pathlib import Path

from foamsmc.errors import InputError
from foamsmc.tables import finite_number


def built(case_dir: str | Path) -> Path:
    """``case_dir`` if foamsmc build-case wrote it (it has case.yaml), else an InputError."""
    d = Path(case_dir)
    if not (d / "case.yaml").is_file():
        raise InputError("not an smcFoam case folder of foamsmc build-case (no case.yaml)",
                         file=str(d))
    return d


def built_case(case_dir: str | Path):
    """The validated case ``case_dir`` was built from (its case.yaml)."""
    from foamsmc.config.case import load_case
    return load_case(built(case_dir) / "case.yaml")


def read(path: str | Path):
    """The dictionary in ``path`` (a mapping of its entries)."""
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile
    path = Path(path)
    if not path.is_file():
        raise InputError("no such file", file=str(path))
    try:
        header = "FoamFile" in path.read_text(errors="replace")[:4000]
        return ParsedParameterFile(str(path), noHeader=not header)
    except Exception as exc:            # PyFoam's parser errors have no common base class
        raise InputError(f"not an OpenFOAM dictionary PyFoam can read ({exc})",
                         file=str(path)) from None


def entry(path: str | Path, key: str) -> str:
    """A top-level entry's value as text."""
    d = read(path)
    try:
        value = d[key]
    except KeyError:
        raise InputError(f"no '{key}' entry", file=str(path)) from None
    return str(value).strip()


def number(path: str | Path, key: str) -> float:
    """A top-level entry that must be a finite number."""
    raw = entry(path, key)
    value = finite_number(raw)
    if value is None:
        raise InputError(f"expected a number, got {raw!r}", file=str(path), key=key)
    return value
