"""Events in a run's time history, shared by every model's post-processing (1D, smcFoam).

Pure functions of arrays in any one consistent set of units.
"""

from __future__ import annotations

import numpy as np


def fill_time(t: np.ndarray, X: np.ndarray, tool_length: float, tol: float) -> float | None:
    """The first time at which the flow front X is within ``tol`` of the tool's end, None if
    it never gets there (``tol`` in X's unit: 1 um of either model's output)."""
    full = np.flatnonzero(np.asarray(X) >= tool_length - tol)
    return float(np.asarray(t)[full[0]]) if full.size else None
