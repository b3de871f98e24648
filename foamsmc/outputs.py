"""Where commands write: checked before any work, never overwritten unasked, written atomically.

A command names its outputs first (:class:`Outputs`): a folder it owns, or files in a folder
shared with others (the fits' NAME_fit.*). The check refuses, before anything is computed, a
path under a file, a folder that cannot be written and existing results without
``--overwrite``. The command then writes into a temporary folder beside the target
(:meth:`Outputs.writing`), which replaces the target only once everything is written: a
failure leaves the old results as they were and nothing half-written.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path
from typing import Iterator, Sequence

from foamsmc.errors import InputError


#: Marks a folder of results foamsmc wrote as a whole (what --overwrite may replace).
MARK = ".foamsmc-results"


class Outputs:
    """A command's output folder (``files`` None: the whole folder is the command's) or
    ``files`` within a folder shared with other commands."""

    def __init__(self, folder: str | Path, *, files: Sequence[str] | None = None,
                 overwrite: bool = False, key: str = "-o/--output"):
        self.folder, self.files, self.overwrite, self.key = Path(folder), files, overwrite, key
        self._check()

    def _check(self) -> None:
        f = self.folder
        where = dict(file=str(f), key=self.key)
        if f.exists() and not f.is_dir():
            raise InputError("is a file, expected a folder for the results", **where)
        parent = next((p for p in [f, *f.parents] if p.exists()), Path("."))
        if not parent.is_dir():
            raise InputError(f"'{parent}' is a file, so no folder can be made under it", **where)
        if not os.access(parent, os.W_OK | os.X_OK):
            raise InputError(f"'{parent}' cannot be written", **where)
        if not f.is_dir():
            return
        if self.overwrite:
            if self.files is None and not (f / MARK).is_file() and \
                    any(p.is_dir() for p in f.iterdir()):
                raise InputError("holds folders foamsmc did not write there; --overwrite "
                                 "replaces only a results folder of foamsmc's (give a new or "
                                 "empty folder)", **where)
            return
        taken = ([n for n in self.files if (f / n).exists()] if self.files is not None
                 else [p.name for p in f.iterdir()][:1])
        if taken:
            what = ", ".join(taken) if self.files is not None else "results"
            raise InputError(f"holds {what} already; give --overwrite to replace "
                             f"{'them' if self.files is not None else 'the folder'}", **where)

    @contextlib.contextmanager
    def writing(self) -> Iterator[Path]:
        """A temporary folder to write into; it becomes the results when the block ends
        without an error, and is removed otherwise."""
        self.folder.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{self.folder.name}.", suffix=".part",
                                    dir=self.folder.parent))
        try:
            yield tmp
            self._commit(tmp)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def _commit(self, tmp: Path) -> None:
        if self.files is not None:                 # files into a shared folder, one by one
            self.folder.mkdir(parents=True, exist_ok=True)
            for p in sorted(tmp.iterdir()):
                target = self.folder / p.name
                if target.is_dir() and not target.is_symlink():
                    shutil.rmtree(target)          # a sub-folder of results (post's oned/)
                os.replace(p, target)
            return
        (tmp / MARK).write_text("results written by foamsmc; --overwrite may replace this folder\n")
        old = None
        if self.folder.exists():                  # --overwrite: keep the old until the swap
            # a name of its own (never a user's entry beside the target)
            old = Path(tempfile.mkdtemp(prefix=f".{self.folder.name}.", suffix=".old",
                                        dir=self.folder.parent))
            os.rmdir(old)
            os.replace(self.folder, old)
        os.replace(tmp, self.folder)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
