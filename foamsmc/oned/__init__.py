"""The 1D macroscale press-rheometer model (model.md §3).

- :mod:`.model`       the discrete equations and one implicit step
- :mod:`.temperature` the charge temperature (closed form or through-thickness conduction)
- :mod:`.solver`      time stepping, the press switch, filling, the recorded history
- :mod:`.output`      timeseries.csv, profiles.csv, plots, summary
"""

from foamsmc.oned.solver import Result, run  # noqa: F401
