"""The virtual press controller (model.md §2).

The 1D model's implementation; smcFoam's is libsmc's pressController, built
from the same ``press`` section and held to the same laws by
tests/test_press_cpp.py (docs/press.md).  A controller states the closing
speed of a time step as a constraint g(hdot, F) = 0 that the solver satisfies
together with the flow, so that force control is implicit and time-step
independent where the law allows it:

- velocity mode (all controllers, until F reaches F_max): hdot = the profile's
  speed at the gap h, linearly interpolated between the (h_i, hdot_i) pairs;
- ``exact`` (default): after the switch, F = F_max at every step, as a press
  with parallelism control achieves.  The solver follows the root nearest the
  previous hdot (Newton from there), which is the physical branch: F is not a
  monotone function of hdot after the switch (model.md §2);
- ``pi``: a continuous PI law on the normalised force error e = (F_max - F)/F_max,
  hdot = hdot_m (I + K_p e), dI/dt = e/T_i, I = 1 at the switch (bumpless),
  applied implicitly (e at the end of the step): independent of the step;
- ``pi_paper``: the paper's discrete law, taken literally with its gains acting
  per time step, hdot_{l+1} = hdot_l + P_p eps_l + P_i sum_{i=l0..l} (eps_i/2) dt,
  eps_i = e_i hdot_m (SI units: eps in m/s, P_i in 1/s).  Its behaviour depends
  on dt: the "P" term is an integral action per step, the "I" term a double one.

Closing speeds are negative (the gap shrinks); hdot_m is the profile speed at
the switch.
"""

from __future__ import annotations

import dataclasses

import numpy as np


@dataclasses.dataclass(frozen=True)
class Profile:
    """Closing-speed profile: pairs (gap h_i in m, speed hdot_i in m/s), gaps decreasing."""

    gaps: tuple[float, ...]
    speeds: tuple[float, ...]

    @classmethod
    def from_pairs(cls, pairs) -> "Profile":
        gaps, speeds = zip(*pairs)
        return cls(tuple(map(float, gaps)), tuple(map(float, speeds)))

    def speed(self, h: float) -> float:
        """hdot at gap h: linear in h between pairs, constant beyond the ends."""
        return float(np.interp(h, self.gaps[::-1], self.speeds[::-1]))


class Controller:
    """State machine of the press: velocity mode, then force control from the switch on."""

    def __init__(self, profile: Profile, max_force: float, kind: str = "exact",
                 P_p: float = 0.5, P_i: float = 0.5, K_p: float = 0.5, T_i: float = 0.05):
        if kind not in ("exact", "pi", "pi_paper"):
            raise ValueError(f"unknown controller {kind!r}")
        self.profile, self.max_force, self.kind = profile, float(max_force), kind
        self.P_p, self.P_i, self.K_p, self.T_i = P_p, P_i, K_p, T_i
        self.mode = "velocity"
        self.hdot_m = None          # profile speed at the switch
        self.integral = 1.0         # I of the continuous PI
        self.eps_sum = 0.0          # sum of eps_i dt / 2 of the paper's law
        self.hdot_last = None
        self.eps_last = 0.0

    @classmethod
    def from_case(cls, press) -> "Controller":
        """From a validated case's ``press`` section."""
        return cls(Profile.from_pairs(press.profile), press.max_force, press.controller,
                   press.P_p, press.P_i, press.pi.K_p, press.pi.T_i)

    @property
    def switched(self) -> bool:
        return self.mode == "force"

    def error(self, F: float) -> float:
        """Normalised force error e = (F_max - F)/F_max."""
        return (self.max_force - F) / self.max_force

    def switch(self, h: float, hdot: float) -> None:
        """Enter force control (F has reached F_max) with the current speed."""
        self.mode = "force"
        self.hdot_m = self.profile.speed(h)
        self.hdot_last = hdot
        self.integral = 1.0
        self.eps_sum = 0.0
        self.eps_last = 0.0

    def constraint(self, h: float, hdot: float, F: float, dt: float) -> float:
        """g(hdot, F) of the step from gap h over dt; dimensionless, 0 when satisfied."""
        if self.mode == "velocity":
            ref = self.profile.speed(h)
            return (hdot - ref) / abs(ref)
        if self.kind == "exact":
            return -self.error(F)
        scale = abs(self.hdot_m)
        if self.kind == "pi":
            e = self.error(F)
            return (hdot - self.hdot_m * (self.integral + dt * e / self.T_i + self.K_p * e)) / scale
        # pi_paper: explicit in the history, the step's F does not enter
        return (hdot - self.paper_speed(dt)) / scale

    def paper_speed(self, dt: float) -> float:
        """hdot_{l+1} of the paper's law from the accepted history."""
        return self.hdot_last + self.P_p * self.eps_last + self.P_i * (self.eps_sum + self.eps_last * dt / 2)

    def accept(self, hdot: float, F: float, dt: float) -> None:
        """Record an accepted step (its closing speed and force)."""
        if self.mode != "force":
            return
        e = self.error(F)
        if self.kind == "pi":
            self.integral += dt * e / self.T_i
        elif self.kind == "pi_paper":
            self.eps_sum += self.eps_last * dt / 2
            self.eps_last = e * self.hdot_m
        self.hdot_last = hdot
