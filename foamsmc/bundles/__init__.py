"""Fiber bundles resolved one by one (model.md §5).

- :mod:`.generation`: the initial population of a stack (build-case writes it into the case:
  constant/bundles.csv and bundles.vtu)
- :mod:`.laying`: the population's heights relaxed until no two bundles interpenetrate
- :mod:`.fields`: the bundles' orientation tensor and fiber volume fraction per cell
- :mod:`.drag`: the slender-body drag coefficients

A run's bundle results are read by foamsmc.foam.bundle_results (the solver's output).
"""

from foamsmc.bundles.generation import Bundles, from_case, generate  # noqa: F401
