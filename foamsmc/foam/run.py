"""`foamsmc run`: run a built case through its Allrun, following the solver's log.

The case's Allrun is the one definition of the steps (blockMesh, setFields, decomposePar,
the solver, reconstructPar); this module starts it, checks the mesh against the 0/T that
build-case wrote, and reads the solver's log line by line while it grows: ``Time = <t>``
drives a progress bar of simulated time against endTime (with ETA), smcFoam's
``Press: t = ..., h = ..., hdot = ..., F = ..., mode = ...`` lines its status.  A failing
step raises :class:`FoamRunError` with the end of that step's log.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from foamsmc.errors import InputError
from foamsmc.foam import dictionary
from foamsmc.foam.build import decompose_par_dict
from foamsmc.foam.environment import ROOT, TAIL, FoamRunError, foam_command, tail  # noqa: F401
from foamsmc.foam.fields import time_folders, times  # noqa: F401

_TIME = re.compile(r"^Time = ([-+]?\d*\.?\d+(?:[eE][-+]?\d+)?)\s*$")
_PRESS = re.compile(r"^Press:\s*(t\s*=.*?)\s*$")      # the per-step line, not the events
_FAILED = re.compile(r"^FAILED: (.*?)(?: \(log: (\S+)\))?\s*$")


def solver_failure(log: str, app: str = "smcFoam") -> str | None:
    """The cause of a solver stop in words, from its log: a floating-point exception (OpenFOAM's
    sigFpe trap: a division by zero, an overflow or an invalid operation) with the time, the
    outer iteration, the last equation solved and the routine it stopped in; an OpenFOAM fatal
    error's message (smcFoam's own checks say there what diverged, where and what to try); a
    rank stopped by a signal from outside (mpirun's report); None if the log shows none of them."""
    # the trap itself, not OpenFOAM's banner "trapFpe: Floating point exception trapping enabled"
    trap = re.search(r"sigFpe|^(?!trapFpe:).*Floating point exception(?! trapping)", log, re.M)
    if trap:
        before = log[:trap.start()]
        t = re.findall(r"^Time = (\S+)", before, re.M)
        it = re.findall(r"^PIMPLE: iteration (\d+)", before.rsplit("\nTime = ", 1)[-1], re.M)
        solved = re.findall(r"Solving for (\w+), Initial residual = ([^,\s]+)", before)
        frames = re.findall(r"^#\d+\s+(Foam::[\w:~<>]+)", log[len(before):], re.M)
        inside = next((f for f in frames if "sigFpe" not in f and "error::" not in f), None)
        where = [f"at t = {t[-1]} s" if t else "before the first time step"]
        if it:
            where.append(f"outer iteration {it[-1]}")
        if solved:
            where.append(f"after solving for {solved[-1][0]} (initial residual {solved[-1][1]})")
        if inside:
            where.append(f"in {inside}")
        return (f"{app} stopped on a floating-point exception (a division by zero, an overflow "
                "or an invalid operation: the solution diverged) " + ", ".join(where) + ". Try "
                "a smaller numerics.foam.max_delta_t, or resume from the last write time with "
                "foamsmc run DIR --resume after changing it")
    m = re.search(r"--> FOAM FATAL (?:IO )?ERROR:?(.*?)(?:\n\s*From |\nFOAM exiting|\Z)",
                  log, re.S)
    if m and m.group(1).strip():
        return f"{app}: " + " ".join(m.group(1).split())
    m = re.search(r"process rank (\d+) .*?exited on signal (\d+) \(([^)]*)\)", log)
    if m:
        return (f"{app}: rank {m.group(1)} was stopped by signal {m.group(2)} ({m.group(3)}) "
                "from outside the solver (killed, or out of memory), not by the solution")
    return None


@dataclasses.dataclass
class RunResult:
    """What a run reached: the case folder, the last simulated time (s), the switch to
    force control (s, None if not seen), the wall time (s)."""

    case_dir: Path
    time: float
    t_switch: float | None
    wall_time: float


def parse_line(line: str) -> dict | None:
    """What a solver log line reports: ``{"t": t}`` for ``Time = t``, the press state for
    smcFoam's per-step ``Press: t = ..., h = ..., mode = ...`` (numbers as SI floats, mode
    a string), None for any other line (also for smcFoam's other ``Press:`` lines: start,
    switch, next control period, end)."""
    m = _TIME.match(line)
    if m:
        return {"t": float(m.group(1))}
    m = _PRESS.match(line)
    if m:
        out = {}
        for item in m.group(1).split(","):
            key, sep, value = item.partition("=")
            if sep:
                key, value = key.strip(), value.strip()
                try:
                    out[key] = float(value)
                except ValueError:
                    out[key] = value
        return out or None
    return None


class Progress:
    """smcFoam's simulated time against its end, from the solver's log lines
    (foamsmc.progress shows it; ``enabled=False``: silent). Until the switch the end is
    ``expected`` (an estimate) or endTime; at the switch it becomes t_switch + endAfterSwitch."""

    def __init__(self, start: float, end: float, end_after_switch: float, enabled: bool,
                 every: float = 30.0, expected: float | None = None):
        from foamsmc.progress import SimulatedTime

        self.t, self.end_time, self.after = start, end, end_after_switch
        self.end = min(expected, end) if expected else end     # the total shown until the switch
        self.press: dict = {}
        self.t_switch: float | None = None
        self.display = SimulatedTime("smcFoam", self.end, start, enabled, every)

    def switched_before(self, press_dat: Path) -> None:
        """Take the switch time of an earlier part of the run from its press.dat, if any."""
        from foamsmc.foam.pressdat import read_press_dat, switch_time
        try:
            ts = switch_time(read_press_dat(press_dat))
        except InputError:
            return
        if ts is not None and ts <= self.t:
            self._switched(ts)

    def _switched(self, ts: float) -> None:
        self.t_switch = ts
        self.end = min(self.end_time, ts + self.after)
        self.display.set_total(self.end)

    def feed(self, line: str) -> None:
        info = parse_line(line)
        if not info:
            return
        if "mode" in info or "h" in info:
            self.press = info
            if self.t_switch is None and info.get("mode") == "force":
                self._switched(float(info.get("t", self.t)))
        if isinstance(info.get("t"), float):
            self._advance(info["t"])

    def _advance(self, t: float) -> None:
        self.t = t
        if self.t_switch is None and t >= self.end < self.end_time:   # later than expected
            self.end = min(self.end_time, t + self.after)
            self.display.set_total(self.end)
        self.display.advance(t, self._status())

    def _status(self) -> str:
        p = self.press
        parts = []
        if isinstance(p.get("h"), float):
            parts.append(f"h {p['h'] * 1e3:.3f} mm")
        if isinstance(p.get("F"), float):
            parts.append(f"F {p['F'] * 1e-3:.0f} kN")
        if "mode" in p:
            parts.append(str(p["mode"]))
        return ", ".join(parts)

    def write(self, text: str) -> None:
        self.display.write(text)

    def close(self) -> None:
        self.display.close()


@dataclasses.dataclass
class RunState:
    """How far a case's run got: the latest time folder in the case (reconstructed) and in
    processor0 (None: none), whether the solver's log ends as a finished run does (``End``
    among its last lines), and
    whether a run holds the case's lock."""

    latest: float | None
    latest_decomposed: float | None
    finished: bool
    running: bool

    @property
    def decomposed_ahead(self) -> bool:
        """The latest times are in processor*/ only (not reconstructed)."""
        return self.latest_decomposed is not None and (
            self.latest is None or self.latest_decomposed > self.latest)

    def warnings(self) -> list[str]:
        """What a user reading the results must know (empty for a finished run)."""
        out = []
        if self.running:
            out.append("a run of this case is going on: these are its results so far")
        elif not self.finished:
            out.append("the run is unfinished (its solver log does not end with 'End': "
                       "stopped, failed or not started)")
        if self.decomposed_ahead:
            out.append(self.decomposed_note())
        return out

    def decomposed_note(self) -> str:
        return (f"times up to {self.latest_decomposed:g} s are only in processor*/ (not "
                "reconstructed): foamsmc run DIR --resume finishes the run, or reconstructPar "
                "-newTimes in DIR")


def run_state(case_dir: str | Path) -> RunState:
    d = Path(case_dir)
    root = [float(p.name) for p in time_folders(d)]
    dec = [float(p.name) for p in time_folders(d / "processor0")]
    try:
        app = dictionary.entry(d / "system" / "controlDict", "application")
    except (InputError, OSError):
        app = "smcFoam"
    lines = [ln.strip() for ln in tail(d / f"log.{app}", 5).splitlines() if ln.strip()]
    holder = _lock_holder(d / LOCK)
    return RunState(max(root, default=None), max(dec, default=None),
                    "End" in lines,          # parallel: "Finalising parallel run" after it
                    holder is not None and _alive(holder))


def _case_dir(case_dir: str | Path) -> Path:
    d = Path(case_dir)
    if not (d / "Allrun").is_file() or not (d / "system" / "controlDict").is_file():
        raise InputError("not a case folder built by `foamsmc build-case` (no Allrun or "
                         "system/controlDict)", file=str(d))
    for needed in ("system/decomposeParDict", "constant/pressProperties"):
        if not (d / needed).is_file():
            raise InputError(f"{needed} is missing (build the case anew: foamsmc build-case "
                             "--overwrite)", file=str(d))
    return d


def _allrun(d: Path, args: list[str], progress: Progress | None) -> None:
    """./Allrun ARGS in ``d``; follow the solver log into ``progress``; raise on failure."""
    app = dictionary.entry(d / "system" / "controlDict", "application")
    log = d / f"log.{app}"
    offset = log.stat().st_size if log.exists() else 0    # -resume appends to the log
    start = offset                                          # where this run's output begins
    # the environment of this installation (OpenFOAM, smcFoam; etc/openfoam.sh), then the case's
    # own Allrun; its own process group: a signal to foamsmc stops Allrun, mpirun and the
    # solver together
    script = (f'source "{ROOT}/etc/openfoam.sh" && '
              '{ { setup_openfoam && setup_solver; } > log.setup_openfoam 2>&1 || '
              '{ tail -n 30 log.setup_openfoam >&2; '
              'echo "FAILED: setup_openfoam or setup_solver (log: log.setup_openfoam)" >&2; '
              'exit 1; }; } && exec bash ./Allrun "$@"')
    proc = subprocess.Popen(["bash", "-c", script, "bash", *args], cwd=d, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, bufsize=1,
                            start_new_session=True)
    said: list[str] = []

    def relay():
        for line in proc.stdout:
            said.append(line.rstrip("\n"))
            if progress is not None and line.startswith("Running "):
                progress.write(line.rstrip("\n"))

    reader = threading.Thread(target=relay, daemon=True)
    reader.start()
    partial = ""

    def follow():
        nonlocal offset, partial
        if progress is None or not log.exists():
            return
        with log.open("rb") as fh:
            fh.seek(offset)
            chunk = fh.read()
        offset += len(chunk)
        lines = (partial + chunk.decode(errors="replace")).split("\n")
        partial = lines.pop()
        for line in lines:
            progress.feed(line)

    try:
        while proc.poll() is None:
            follow()
            time.sleep(0.2)
    except BaseException:                 # Ctrl-C, SIGTERM (RunStopped), anything else
        _stop_group(proc)
        raise
    reader.join()
    follow()
    if proc.returncode:
        failed = [m for m in map(_FAILED.match, said) if m]
        if failed and failed[-1].group(2):
            what, name = failed[-1].group(1), failed[-1].group(2)
            cause = solver_failure(_read_from(d / name, start), app) \
                if name == f"log.{app}" and (d / name).is_file() else None
            raise FoamRunError(f"{what} failed in {d} (exit code {proc.returncode})"
                               + (f": {cause}" if cause else "") + f"; last {TAIL} lines of "
                               f"{d / name}:\n{tail(d / name)}")
        raise FoamRunError(f"./Allrun {' '.join(args)} failed in {d} (exit code "
                           f"{proc.returncode}):\n" + "\n".join(said[-TAIL:]))


def _read_from(path: Path, offset: int) -> str:
    """The text of ``path`` from byte ``offset`` on (a resumed run's part of its log)."""
    with path.open("rb") as fh:
        fh.seek(offset)
        return fh.read().decode(errors="replace")


class RunStopped(Exception):
    """The run was stopped by a signal (SIGINT, SIGTERM, SIGHUP)."""

    def __init__(self, signum: int):
        self.signum = signum
        super().__init__(f"stopped by {signal.Signals(signum).name}")


def _stop_group(proc: subprocess.Popen, grace: float = 10.0) -> None:
    """SIGTERM to the run's whole process group (mpirun passes it to its ranks), SIGKILL
    after ``grace`` seconds."""
    for sig, wait in ((signal.SIGTERM, grace), (signal.SIGKILL, None)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


@contextlib.contextmanager
def _signals_stop_the_run():
    """SIGTERM and SIGHUP end the run as Ctrl-C does (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def stop(signum, frame):
        raise RunStopped(signum)

    # (a signal the run was started to ignore, nohup's SIGHUP, stays ignored)
    old = {s: signal.signal(s, stop) for s in (signal.SIGTERM, signal.SIGHUP)
           if signal.getsignal(s) is not signal.SIG_IGN}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


LOCK = ".foamsmc-run.lock"


@contextlib.contextmanager
def case_lock(d: Path):
    """One run per case folder: DIR/.foamsmc-run.lock holds the running process's id. A lock
    whose process is gone (a run killed with SIGKILL, a crashed machine) is reported and
    taken over."""
    lock = d / LOCK
    for _ in range(2):
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            break
        except FileExistsError:
            pid = _lock_holder(lock)
            if pid is not None and _alive(pid):
                raise InputError(f"a run of this case is going on (process {pid}, lock "
                                 f"{lock}); wait for it or stop it first", file=str(d)) from None
            print(f"foamsmc: warning: {lock} is stale (process {pid} is gone: a run that did "
                  "not end cleanly); taking it over", file=sys.stderr)
            lock.unlink(missing_ok=True)
    else:
        raise InputError(f"cannot take the lock {lock}", file=str(d))
    with os.fdopen(fd, "w") as fh:
        fh.write(f"{os.getpid()}\n")
    try:
        yield
    finally:
        lock.unlink(missing_ok=True)


def _lock_holder(lock: Path) -> int | None:
    """The process id written in a case's lock, None if there is none or it is unreadable."""
    try:
        return int(lock.read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def prepare_case(case_dir: str | Path) -> Path:
    """Mesh and initial fields (./Allrun -prepare: blockMesh, alpha.smc, setFields), then,
    for a case whose 0/A came per cell from an orientation file,
    :func:`foamsmc.foam.build.check_cell_centres`."""
    from foamsmc.foam.build import ORIENTATION_FILE, check_cell_centres
    d = _case_dir(case_dir)
    _allrun(d, ["-prepare"], None)
    if (d / ORIENTATION_FILE).is_file():
        check_cell_centres(d)
    return d


def run_case(case_dir: str | Path, np: int | None = None, resume: bool = False,
             progress: bool = True) -> RunResult:
    """Run the case in ``case_dir`` to its end.

    Fresh: :func:`prepare_case`, then the solver from t = 0 (refused by Allrun if the case
    has results).  ``resume``: the solver from the latest time, no re-meshing.  ``np``:
    processors (rewrites system/decomposeParDict; None keeps the case's
    ``numerics.foam.processors``).  ``progress``: bar (or status lines off a terminal).
    """
    d = _case_dir(case_dir)
    if np is not None and np < 1:
        raise InputError(f"--np must be at least 1, got {np}", key="--np")
    with case_lock(d), _signals_stop_the_run():
        dpd = d / "system" / "decomposeParDict"
        before = dpd.read_text()
        if np is not None and dictionary.number(dpd, "numberOfSubdomains") != np:
            dpd.write_text(decompose_par_dict(np))
        try:
            return _run(d, resume, progress)
        except BaseException:
            # a failed or stopped run keeps its results and the case's own decomposition
            dpd.write_text(before)
            raise


def expected_end(d: Path, end: float, after: float) -> float:
    """When the run will likely end: the 1D model's switch of the same case plus
    ``after`` (the 1D model solved only to its switch: about a second), else ``end``
    (endTime); the progress bar's total until the solver's own switch replaces it."""
    try:
        from foamsmc.config.case import load_case
        from foamsmc.oned import run
        r = run(load_case(d / "case.yaml", ["output.end_after_switch=1 ms"]), progress=False)
    except Exception:                  # any case the 1D model cannot run: endTime
        return end
    return min(end, r.t_switch + after) if r.t_switch is not None else end


def _run(d: Path, resume: bool, progress: bool) -> RunResult:
    t0 = time.perf_counter()
    if not resume:
        if progress:
            print(f"meshing {d} (log.blockMesh, log.setFields)", flush=True)
        prepare_case(d)
    control = d / "system" / "controlDict"
    end = dictionary.number(control, "endTime")
    after = dictionary.number(d / "constant" / "pressProperties", "endAfterSwitch")
    written = times(d) if resume else []
    start = written[-1] if written else 0.0
    bar = Progress(start, end, after, progress,
                   expected=expected_end(d, end, after) if progress else None)
    if resume:
        bar.switched_before(d / "postProcessing" / "press.dat")
    try:
        _allrun(d, ["-resume"], bar)
    finally:
        bar.close()
    return RunResult(d, bar.t, bar.t_switch, time.perf_counter() - t0)
