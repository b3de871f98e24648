"""Characterization fits: material-card parameters from measurements.

One module per fit (:mod:`.viscosity`, :mod:`.compaction`, :mod:`.friction`,
:mod:`.thermal`); each exposes ``fit(...)`` returning a :class:`~.report.FitResult`
and ``run(...)`` that reads the measurements and writes the outputs.
"""

#: How far beyond a trial's highest pressure its last slope may carry the compaction table
#: (p_max at most this times the highest pressure of every trial; docs/refuses.md). Here, not
#: in :mod:`.compaction`, so that the CLI's help can name it without importing the fits.
COMPACTION_EXTRAPOLATION = 1.2
#: Most pressure levels of a compaction table (foamsmc fit compaction --levels): 1000 levels are
#: 0.1 bar apart at 100 bar.
COMPACTION_MAX_LEVELS = 1000
