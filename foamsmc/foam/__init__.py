"""The OpenFOAM pipeline of a case: smcFoam case folders, runs and their results.

- :mod:`.build` `foamsmc build-case`: the case folder from a validated case (templates/)
- :mod:`.run`   `foamsmc run`: its Allrun, with a progress bar from the solver log
- :mod:`.post`  `foamsmc post`: press.dat as timeseries.csv, plots, the 1D model overlay
- :mod:`.export` `foamsmc export`: orientation and fiber volume fraction per element (vtu, abaqus)

See docs/foam.md and docs/foam_case_contract.md.
"""

from foamsmc.foam.build import build_case  # noqa: F401
from foamsmc.foam.export import export  # noqa: F401
from foamsmc.foam.post import post_case  # noqa: F401
from foamsmc.foam.run import run_case  # noqa: F401
