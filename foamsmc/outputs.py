"""Where commands write: checked before any work, never overwritten unasked, written atomically.

A command names its outputs first (:class:`Outputs`): a folder it owns, or files in a folder
shared with others (the fits' NAME_fit.*). The check refuses, before anything is computed, a
path under a file, a folder that cannot be written (tried: a temporary entry is made and
removed, since a permission check passes as root), a folder of its own that is the current
folder or one of its ancestors, an output that holds (or is) one of the command's inputs
(:func:`check_location`) and existing results without ``--overwrite``. The command then
writes into a temporary folder beside the target (:meth:`Outputs.writing`), which replaces
the target only once everything is written: a failure leaves the old results as they were
and nothing half-written.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path
from typing import Iterable, Iterator, Sequence

from foamsmc.errors import InputError


#: Marks a folder of results foamsmc wrote as a whole (what --overwrite may replace).
MARK = ".foamsmc-results"


def _resolved(path: str | Path) -> Path:
    """``path`` absolute, with its symbolic links resolved as far as it exists."""
    p = Path(os.path.abspath(path))
    try:
        return p.resolve()
    except (OSError, RuntimeError):
        return p


def _within(inner: Path, outer: Path) -> bool:
    """``inner`` is ``outer`` or lies in it (both resolved)."""
    return inner == outer or outer in inner.parents


def check_location(folder: str | Path, *, key: str = "-o/--output",
                   inputs: Iterable[str | Path] = (), files: Sequence[str] | None = None
                   ) -> None:
    """Refuse an output location that no command can write, before any work.

    folder: the output folder (``files`` None: a folder the command owns and replaces as a
    whole) or the folder that receives ``files``. Refused: the folder is a file or lies under
    one; the place its temporary folder is made cannot be written (tried, not asked: as root
    ``os.access`` says yes to /proc); a folder of its own that is the current folder or holds
    it; an output that holds or is one of ``inputs`` (the command's own input files and
    folders: ``--overwrite`` would delete them).
    """
    f = Path(folder)
    where = dict(file=str(f), key=key)
    if f.exists() and not f.is_dir():
        raise InputError("is a file, expected a folder for the results", **where)
    parent = next((p for p in [f, *f.parents] if p.exists()), Path("."))
    if not parent.is_dir():
        raise InputError(f"'{parent}' is a file, so no folder can be made under it", **where)
    probes = [next((p for p in [f.parent, *f.parent.parents] if p.is_dir()), Path("."))]
    if files is not None and f.is_dir():
        probes.append(f)                         # the files are moved into it
    for probe in dict.fromkeys(probes):
        try:
            os.rmdir(tempfile.mkdtemp(prefix=".foamsmc-check.", dir=probe))
        except OSError as exc:
            raise InputError(f"'{probe}' cannot be written ({exc.strerror or exc}); give a "
                             "folder where you can create files", **where) from None
    out = _resolved(f)
    if files is None:
        try:
            cwd = _resolved(Path.cwd())
        except OSError:
            cwd = None
        if cwd is not None and _within(cwd, out):
            raise InputError("is the current folder" + ("" if out == cwd else " or holds it")
                             + ": the results are a folder of their own, which --overwrite "
                             "replaces as a whole; give a new folder such as results/NAME",
                             **where)
    targets = [out] if files is None else [out / n for n in files]
    for item in inputs:
        src = _resolved(item)
        hit = next((t for t in targets if _within(src, t)), None)
        if hit is not None:
            what = "holds" if files is None else f"the result {hit.name} there would replace"
            raise InputError(f"{what} {item}, an input of this command; give another output "
                             "folder", **where)


class Outputs:
    """A command's output folder (``files`` None: the whole folder is the command's) or
    ``files`` within a folder shared with other commands. ``inputs``: the command's input
    files and folders, which the output must not hold (:func:`check_location`)."""

    def __init__(self, folder: str | Path, *, files: Sequence[str] | None = None,
                 overwrite: bool = False, key: str = "-o/--output",
                 inputs: Iterable[str | Path] = ()):
        self.folder, self.files, self.overwrite, self.key = Path(folder), files, overwrite, key
        self.inputs = [Path(p) for p in inputs]
        self._check()

    def _check(self) -> None:
        f = self.folder
        where = dict(file=str(f), key=self.key)
        check_location(f, key=self.key, inputs=self.inputs, files=self.files)
        if not f.is_dir():
            return
        if self.overwrite:
            if self.files is None and not (f / MARK).is_file() and any(f.iterdir()):
                raise InputError(f"holds files foamsmc did not write (no {MARK} marker); "
                                 "--overwrite replaces only a results folder of foamsmc's "
                                 "(give a new or empty folder, or remove this one yourself)",
                                 **where)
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
