"""The OpenFOAM pipeline of a case: smcFoam case folders, runs and their results.

- :mod:`.build` `foamsmc build-case`: the case folder from a validated case (foamsmc/templates/)
- :mod:`.run`   `foamsmc run`: its Allrun, with a progress bar from the solver log
- :mod:`.post`  `foamsmc post`: press.dat as timeseries.csv, plots, the 1D model overlay
- :mod:`.export` `foamsmc export`: orientation and fiber volume fraction per element (vtu, abaqus)
- below them: :mod:`.environment` (this installation's OpenFOAM, one utility run in it),
  :mod:`.fields` (time folders and cell fields, foamlib), :mod:`.pressdat` (press.dat),
  :mod:`.dictionary` (case dictionaries, PyFoam), :mod:`.gap` (profiles through the gap),
  :mod:`.bundle_results` (a bundle run's results)

See docs/foam.md and docs/foam_case_contract.md.
"""

from foamsmc.foam.build import build_case  # noqa: F401
from foamsmc.foam.export import export  # noqa: F401
from foamsmc.foam.post import post_case  # noqa: F401
from foamsmc.foam.run import run_case  # noqa: F401
