"""The environment of this installation for OpenFOAM's utilities and smcFoam
(etc/openfoam.sh: setup_openfoam, setup_solver), and running one utility in it."""

from __future__ import annotations

import subprocess
from pathlib import Path

#: The checkout: etc/ (the environment) and build/ (OpenFOAM's source tree, smcFoam).
ROOT = Path(__file__).resolve().parents[2]

#: Lines of a failing step's log shown in the error.
TAIL = 30

class FoamRunError(RuntimeError):
    """An OpenFOAM step of a case failed; the message ends with the end of its log."""


def tail(path: Path, n: int = TAIL) -> str:
    """The last ``n`` lines of a text file ('' if it does not exist)."""
    try:
        return "".join(path.read_text(errors="replace").splitlines(keepends=True)[-n:])
    except FileNotFoundError:
        return ""


def foam_command(argv: list[str], cwd: str | Path, log: str) -> None:
    """Run one OpenFOAM utility in the project's environment (etc/openfoam.sh,
    setup_openfoam) in ``cwd``, its output in ``cwd/log``; FoamRunError on failure."""
    cwd = Path(cwd)
    script = f'source "{ROOT}/etc/openfoam.sh" && setup_openfoam >/dev/null && exec "$@"'
    with (cwd / log).open("w") as fh:
        rc = subprocess.run(["bash", "-c", script, "bash", *argv], cwd=cwd, stdout=fh,
                            stderr=subprocess.STDOUT).returncode
    if rc:
        raise FoamRunError(f"{' '.join(argv)} failed in {cwd} (exit code {rc}); last {TAIL} "
                           f"lines of {cwd / log}:\n{tail(cwd / log)}")
