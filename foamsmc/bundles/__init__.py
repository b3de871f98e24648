"""Fiber bundles resolved one by one (physics notes 5; issue 6).

- :mod:`.generation`: the initial population of a stack (build-case writes it into the case:
  constant/bundles.csv and bundles.vtu)
"""

from foamsmc.bundles.generation import Bundles, from_case, generate  # noqa: F401
