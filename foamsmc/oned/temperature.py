"""Temperature of the charge in the 1D model (model.md §3).

In plug flow every material point of the charge has touched both molds for the
same time, so the temperature depends on time (and on z) but not on x.  Two
models, selected by ``numerics.oned.temperature``:

- ``dirichlet``: the paper's closed form for the average temperature between
  plates in ideal contact (with the typo fixed), clock started at the first
  contact of the upper mold, uniform T_0 (the pre-heating is ignored);
- ``conduction``: through-thickness conduction with the gap conductance k at
  both molds, started from the profile left by ``preheat_time`` on the bottom
  mold with an adiabatic top (more faithful: the Biot number k h/kappa is
  only about 11).

Either gives the effective zero-shear viscosity of the step: eta0 at the
average temperature (the paper's choice, ``viscosity_average: temperature``), or
the thickness average of eta0(T(z)) (``viscosity``), which is what a plug flow
with a uniform strain rate actually averages.
"""

from __future__ import annotations

import numpy as np

from foamsmc.materials import thermal
from foamsmc.materials.viscosity import zero_shear_viscosity


class ChargeTemperature:
    """Temperature history of the charge; advanced by the time stepper."""

    def __init__(self, case):
        m, p, num = case.material, case.process, case.numerics.oned
        self.model, self.average_of = num.temperature, num.viscosity_average
        self.kappa, self.k = m.thermal.conductivity, m.thermal.gap_conductance
        self.rho, self.cp = m.density, m.thermal.specific_heat
        self.T0, self.TM = p.initial_temperature, p.mold_temperature
        self.visc = m.viscosity
        self.fourier = 0.0
        if self.model == "conduction":
            mold = thermal.Contact(self.k, self.TM)
            # the upper mold touches: t = 0 of the 1D model, both sides in contact
            self.slab = thermal.SlabConduction(num.thickness_cells, self.kappa, self.rho, self.cp,
                                               bottom=mold, top=mold)
            self.profile = thermal.preheated_profile(
                num.thickness_cells, case.geometry.stack_height, self.kappa, self.rho, self.cp,
                self.k, self.T0, self.TM, p.preheat_time)
        else:
            self.profile = None

    @property
    def average(self) -> float:
        """Thickness-averaged temperature (K)."""
        if self.model == "conduction":
            return float(np.mean(self.profile))
        return float(thermal.dirichlet_average_temperature(self.fourier, self.T0, self.TM))

    def zero_shear_viscosity(self) -> float:
        """Effective eta0 of the charge (Pa s), see the module docstring."""
        v = self.visc
        if self.average_of == "viscosity" and self.model == "conduction":
            return float(np.mean(zero_shear_viscosity(self.profile, v.D1, v.T_star, v.alpha1, v.alpha2)))
        return float(zero_shear_viscosity(self.average, v.D1, v.T_star, v.alpha1, v.alpha2))

    def advance(self, dt: float, h_old: float, h_new: float) -> None:
        """Advance over a step in which the gap went from h_old to h_new (m)."""
        if self.model == "conduction":
            self.profile = self.slab.step(self.profile, dt, 0.5 * (h_old + h_new))
        else:
            # Fourier number int kappa/(rho c_p h^2) dt, exact for a linear h(t) over the step
            self.fourier += self.kappa / (self.rho * self.cp) * dt / (h_old * h_new)
