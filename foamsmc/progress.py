"""Progress of a long computation in simulated time, for the 1D model and smcFoam: a tqdm bar
on a terminal, otherwise a status line every tenth of the total or every ``every`` seconds of
wall time, whichever comes first (a log file or a CI job sees the run move too)."""

from __future__ import annotations

import sys
import time


class SimulatedTime:
    """Simulated time ``t`` against a ``total`` that may be revised (an estimated end)."""

    def __init__(self, name: str, total: float, start: float = 0.0, enabled: bool = True,
                 every: float = 30.0, stream=None):
        self.name, self.total, self.t = name, total, start
        self.every, self._last, self._next = every, time.monotonic(), start
        self.enabled, self.stream, self.bar = enabled, stream or sys.stdout, None
        if enabled:
            from tqdm import tqdm
            self.bar = tqdm(total=total, initial=start, unit="s", desc=name, disable=None,
                            file=stream, bar_format="{desc} {percentage:3.0f}%|{bar}| "
                            "{n:.3f}/{total:.3f} s simulated [{elapsed}<{remaining}]{postfix}")
            if self.bar.disable:              # not a terminal: status lines instead
                self.bar = None

    def set_total(self, total: float) -> None:
        self.total = total
        if self.bar is not None:
            self.bar.total = total
            self.bar.refresh()

    def advance(self, t: float, status: str = "") -> None:
        """Now at simulated time ``t``; ``status`` is shown beside the bar or on the line."""
        self.t = t
        if self.bar is not None:
            if status:
                self.bar.set_postfix_str(status, refresh=False)
            self.bar.update(min(t, self.total) - self.bar.n)
        elif self.enabled and (t >= self._next or time.monotonic() - self._last >= self.every):
            print(f"{self.name} t = {t:.4g} s of {self.total:.4g} s  {status}".rstrip(),
                  file=self.stream, flush=True)
            self._next = t + 0.1 * self.total
            self._last = time.monotonic()

    def write(self, text: str) -> None:
        if self.bar is not None:
            self.bar.write(text)
        elif self.enabled:
            print(text, file=self.stream, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
