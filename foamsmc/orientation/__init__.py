"""Fiber orientation and anisotropic viscosity (model.md §1.4).

Modules
-------
closures
    Fourth-order closures A4 = closure(A): ``linear``, ``quadratic``,
    ``hybrid``, ``ibof`` (Chung & Kwon 2002), registry ``CLOSURES`` / ``get``.
jeffery
    Jeffery / Folgar-Tucker rate ``jeffery_rate``, ``velocity_gradient_parts``,
    the ``integrate`` helper, ``project_physical`` and the exact planar
    elongation solution ``planar_elongation_exact`` (model.md §6.1).
stress
    The one stress form sigma = -p I + 2 eta D' + eta2 (A4:D - (A:D) I / 3):
    ``fiber_stress``, ``stress``, ``viscosity_tensor``, ``planar_components``.

All tensors are Cartesian numpy arrays batched over leading axes, shape
(..., 3, 3) or (..., 3, 3, 3, 3); everything is units-free or SI.
"""
