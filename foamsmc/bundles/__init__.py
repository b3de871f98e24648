"""Fiber bundles resolved one by one (model.md §5; issue 6).

- :mod:`.generation`: the initial population of a stack (build-case writes it into the case:
  constant/bundles.csv and bundles.vtu)
- :mod:`.fields`: the bundles' orientation tensor and fiber volume fraction per cell
"""

from foamsmc.bundles.generation import Bundles, from_case, generate  # noqa: F401
