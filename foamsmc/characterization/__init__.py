"""Characterization fits: material-card parameters from measurements.

One module per fit (:mod:`.viscosity`, :mod:`.compaction`, :mod:`.friction`,
:mod:`.thermal`); each exposes ``fit(...)`` returning a :class:`~.report.FitResult`
and ``run(...)`` that reads the measurements and writes the outputs.
"""
