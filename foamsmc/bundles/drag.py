"""Hydrodynamic resistance of a bundle segment (model.md §5).

Slender-body theory (Batchelor; Cox) for a cylinder of aspect ratio r moving through a matrix of
viscosity eta: the force on a segment of length l moving at v relative to the matrix u is

    F = eta l [c_par p p + c_perp (I - p p)] . (u - v),
    c_par = 2 pi / (ln 2r - 0.807),   c_perp = 4 pi / (ln 2r + 0.193).

Which aspect ratio belongs in the logarithm is a modelling choice: the whole bundle's (the
default, r = l_bundle / 2R) for a segment inside a bundle, or the segment's own (stiffer).
"""

from __future__ import annotations

import math


def coefficients(r: float) -> tuple[float, float]:
    """(c_par, c_perp), dimensionless, for aspect ratio r (model.md §5)."""
    if r <= 2.0:
        raise ValueError(f"slender-body drag needs an aspect ratio well above 1, got {r:g}")
    log = math.log(2.0 * r)
    return 2.0 * math.pi / (log - 0.807), 4.0 * math.pi / (log + 0.193)


def aspect_ratio(case) -> float:
    """The aspect ratio the case's bundles.drag_aspect_ratio selects."""
    f = case.material.fibers
    if case.bundles.drag_aspect_ratio == "segment":
        return case.bundles.segment_length / (2.0 * f.radius)
    return f.r_p
