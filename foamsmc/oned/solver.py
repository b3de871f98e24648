"""Time stepping of the 1D model: adaptive steps, the press switch and the filling as
located events, progress, and the recorded history."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from foamsmc.oned.model import Model, State
from foamsmc.oned.temperature import ChargeTemperature
from foamsmc.press import Controller
from foamsmc.progress import SimulatedTime


@dataclasses.dataclass
class Record:
    """One accepted time (SI)."""

    t: float
    h: float
    hdot: float
    F: float
    X: float
    mode: str
    T_avg: float
    A_avg: np.ndarray
    F_compaction: float
    F_matrix: float
    F_fiber: float
    F_friction: float
    x: np.ndarray        # cell centres
    dx: np.ndarray
    rho: np.ndarray
    v: np.ndarray        # at cell centres
    mold_pressure: np.ndarray
    Axx: np.ndarray


@dataclasses.dataclass
class Result:
    """History of a 1D run; times in s since the upper mold touched the stack."""

    case: object
    records: list[Record]
    t_switch: float | None
    t_fill: float | None
    mass_initial: float
    mass_final: float
    steps: int
    rejected: int
    newton_iterations: int

    def series(self, name: str) -> np.ndarray:
        return np.array([getattr(r, name) for r in self.records])

    @property
    def mass_error(self) -> float:
        """Relative change of the charge mass, int rho h dx."""
        return abs(self.mass_final / self.mass_initial - 1.0)


class NumericalBreakdown(RuntimeError):
    """The 1D model's arithmetic broke down (a non-finite state, a division by zero, a singular
    system): a RuntimeError naming the case and the time (``foamsmc oned`` reports it, nothing
    written)."""


class OneDSolver:
    """Runs the 1D model of a validated case."""

    def __init__(self, case, progress: bool = True):
        self.case = case
        self.num = case.numerics.oned
        self.press = Controller.from_case(case.press)
        self.temperature = ChargeTemperature(case)
        self.model = Model(case, self.press, self.temperature)
        self.progress = progress

    def run(self) -> Result:
        m, out = self.model, self.case.output
        s = m.initial_state()
        self.records = [self._record(s, None)]
        self.mass0 = float(np.sum(m.masses(s)))
        self.t_switch = self.t_fill = None
        self.steps = self.rejected = self.newton = 0
        self.dt = min(self.num.dt_max, 1e-3)
        # simulated time against an estimated end: the switch extrapolated from the force's
        # rise until it happens, then t_switch + end_after_switch
        self.bar = (SimulatedTime("1D model", out.end_after_switch) if self.progress else None)
        try:
            with np.errstate(all="ignore"):      # a non-finite state is checked, not warned of
                s = self._velocity_phase(s)
                if self.t_switch is not None:
                    s = self._force_phase(s)
        except (ZeroDivisionError, FloatingPointError, OverflowError,
                np.linalg.LinAlgError) as exc:
            raise self._breakdown(exc) from None
        except ValueError as exc:
            from foamsmc.errors import InputError
            if isinstance(exc, InputError):
                raise
            raise self._breakdown(exc) from None
        finally:
            if self.bar:
                self.bar.close()
        return Result(self.case, self.records, self.t_switch, self.t_fill, self.mass0,
                      float(np.sum(m.masses(s))), self.steps, self.rejected, self.newton)

    # ------------------------------------------------------------------ phases
    def _velocity_phase(self, s: State) -> State:
        """Closing along the profile until F reaches F_max (located by secant) or max_time."""
        m, num, press = self.model, self.num, self.press
        cut = over = None
        while s.t < self.case.output.max_time - 1e-12:
            dt = min(cut or self.dt, self.case.output.max_time - s.t)
            got = self._land(s, dt, self.temperature.zero_shear_viscosity(), None)
            if got is None and over is not None and over[2] < press.max_force * 1.05:
                # the step cut to land on F_max failed (a very short step of a stiff charge,
                # e.g. with viscosity_average: viscosity): the step that overshot is the switch
                (got, dt), over = over[:2], None
            elif got is None:
                cut = self._shrink(dt, "the Newton iteration did not converge", s)
                continue
            new, f, F, its = got
            if F >= press.max_force * (1 - 1e-4):
                F_old = self.records[-1].F
                frac = (press.max_force - F_old) / (F - F_old) if F > F_old else 0.5
                if frac * dt >= num.dt_min and F > press.max_force * 1.001 and over is None:
                    over = (got, dt, F)
                    cut, self.rejected = max(frac * dt, num.dt_min), self.rejected + 1
                    continue
                self._accept(s, new, f, F, its, dt)   # within 0.1 %: the switch is here
                press.switch(new.h, new.hdot)
                self.t_switch = new.t
                if self.bar:
                    self.bar.set_total(new.t + self.case.output.end_after_switch)
                    self.bar.advance(new.t, "force control")
                return new
            over = None
            change = self._change(s, new)
            if change > 2 and cut is None and dt > num.dt_min:
                self.dt, self.rejected = self._shrink(dt, None, s), self.rejected + 1
                continue
            self._accept(s, new, f, F, its, dt)
            s, cut = new, None
            self.dt = self._grow(dt, change)
            if self.bar:
                self._velocity_progress(s, F, dt)
        return s

    def _velocity_progress(self, s: State, F: float, dt: float) -> None:
        """Move the bar before the switch; its total from the switch extrapolated linearly from
        the force's rise over the last step (revised when it moves by more than 2 %)."""
        F_prev = self.records[-2].F if len(self.records) > 1 else 0.0
        if F > F_prev:
            t_switch = s.t + (self.press.max_force - F) * dt / (F - F_prev)
            total = min(t_switch, self.case.output.max_time) + self.case.output.end_after_switch
            if abs(total - self.bar.total) > 0.02 * self.bar.total:
                self.bar.set_total(total)
        self.bar.advance(s.t, f"velocity control, gap {s.h * 1e3:.2f} mm, F {F / 1e3:.0f} kN")

    def _force_phase(self, s: State) -> State:
        """Force control: one control period T_c at a time until end_after_switch."""
        T_c, num = self.case.press.control_period, self.num
        t_end = min(self.case.output.max_time, self.t_switch + self.case.output.end_after_switch)
        period = T_c
        while s.t < t_end - 1e-12:
            T = min(period, t_end - s.t)
            n = max(1, int(math.ceil(T / self.dt - 1e-9)))
            done = self._control_period(s, T, n)
            # refine the substeps while the change is too large; keep the last result that
            # worked if a finer one fails (e.g. the period in which the tool fills)
            while done is not None and done[1] > 2 and T / n > 2 * num.dt_min:
                finer = self._control_period(s, T, 2 * n)
                self.rejected += 1
                if finer is None:
                    break
                done, n = finer, 2 * n
            if done is None:
                # no closing speed found (the secant from a standing press, or the charge
                # pushing back harder than F_max as its fibers' stress relaxes outward): the
                # press holds the gap for this period if that keeps F at F_max or above
                held = self._control_period(s, T, n, hold=0.0)
                if held is not None and held[0][-1][3] >= self.press.max_force:
                    done = held
            if done is None:
                if T / n < 4 * num.dt_min:
                    raise RuntimeError(f"1D model: force control failed at t = {s.t:.6g} s "
                                       f"(no closing speed gives F = F_max over {T:g} s)")
                self.dt, self.rejected = T / (4 * n), self.rejected + 1
                continue
            substeps, change = done
            for (old, new, f, F, its) in substeps:
                self._accept(old, new, f, F, its, new.t - old.t)
            s = substeps[-1][1]
            self.dt = self._grow(T / n, change)
            # once the tool is full and the charge settles, the press may hold its speed over
            # several control periods (it keeps F = F_max at their end)
            quiet = s.filled and change < 0.1
            period = min(2 * period, num.dt_max) if quiet else T_c
            if self.bar:
                self.bar.advance(s.t, f"force control, gap {s.h * 1e3:.3f} mm")
        return s

    def _control_period(self, s: State, T: float, n: int, hold: float | None = None):
        """Closing speed of one control period so that the controller is satisfied at its end.

        n == 1: a single implicit step with the constraint in its Newton system.
        n > 1: substeps at a held speed, the speed found by secant iteration on g(hdot, F_end).
        ``hold``: n substeps at this closing speed instead (m/s).
        Returns ([(old, new, fields, F, iterations), ...], largest change) or None.
        """
        eta0 = self.temperature.zero_shear_viscosity()   # the temperature lags by a period

        def shoot(hold):
            st, out = s, []
            for _ in range(n):
                got = self._land(st, T / n, eta0, hold)
                if got is None:
                    return None
                out.append((st, *got))
                st = got[0]
            return out

        if hold is not None:
            run = shoot(hold)
        elif n == 1:
            run = shoot(None)
        else:
            run = self._secant(shoot, lambda u, r: self.press.constraint(s.h, u, r[-1][3], T), s.hdot)
        if run is None:
            return None
        change = max(self._change(old, new) for old, new, *_ in run)
        return run, change

    @staticmethod
    def _secant(shoot, g, u0, tol=1e-8, maxiter=40):
        """Root of g(u, shoot(u)) by secant steps, safeguarded by bisection once bracketed."""
        runs = {}

        def G(u):
            r = shoot(u)
            if r is None:
                return None, None
            runs[u] = r
            return g(u, r), r

        g0, r0 = G(u0)
        if g0 is None:
            return None
        lo = hi = None                       # bracket: g(lo) < 0 < g(hi)
        # from a standing press (the mold held after an overshoot) a relative step would not move
        u1 = u0 * (1 - 0.02 * np.sign(g0)) if abs(u0) > 1e-7 else -1e-5
        for _ in range(maxiter):
            if abs(g0) < tol:
                return r0
            if g0 < 0:
                lo = u0
            else:
                hi = u0
            g1, r1 = G(u1)
            if g1 is None:
                return None
            if abs(g1) < tol:
                return r1
            if g1 < 0:
                lo = u1
            else:
                hi = u1
            u2 = u1 - g1 * (u1 - u0) / (g1 - g0) if g1 != g0 else u1 * 1.01
            if lo is not None and hi is not None and not (min(lo, hi) < u2 < max(lo, hi)):
                u2 = 0.5 * (lo + hi)         # secant left the bracket: bisect
            u0, g0, r0, u1 = u1, g1, r1, u2
        return None

    # ------------------------------------------------------------------ helpers
    def _land(self, s: State, dt: float, eta0: float, hold):
        """One step; if the front would pass the tool end, the step lands it there.

        The landed state carries ``fill_fraction``: where in the step the freely flowing
        front would have reached the tool end (linear in the step).
        """
        m = self.model
        got = m.step(s, dt, eta0, 0.0 if s.filled else None, hold=hold)
        if got is not None and not s.filled and got[0].X > m.X_max:
            frac = (m.X_max - s.X) / (got[0].X - s.X)
            got = m.step(s, dt, eta0, (m.X_max - s.X) / dt, hold=hold)
            if got is not None:
                got[0].fill_fraction = frac
        return got

    def _breakdown(self, exc: BaseException) -> "NumericalBreakdown":
        """The error of a run whose arithmetic broke down, naming the case and the time."""
        t = self.records[-1].t if getattr(self, "records", None) else 0.0
        what = str(exc).strip() or type(exc).__name__
        name = getattr(self.case, "name", None)
        where = f"{self.case.file} ({name})" if getattr(self.case, "file", None) else \
            f"case {name}"
        return NumericalBreakdown(
            f"1D model of {where}: the numerics broke down after t = {t:.6g} s "
            f"({type(exc).__name__}: {what[:200]}); check the case's sizes, the press profile "
            "and numerics.oned (dt_max, cells)")

    def _accept(self, old: State, new: State, f, F, its, dt) -> None:
        state = (new.t, new.h, new.hdot, new.X, F)
        if not (all(math.isfinite(float(v)) for v in state)
                and all(np.all(np.isfinite(a)) for a in (new.x, new.v, new.rho, new.A))):
            raise FloatingPointError(f"a non-finite state at t = {new.t:.6g} s")
        self.temperature.advance(dt, old.h, new.h)
        self.press.accept(new.hdot, F, dt)
        self.steps, self.newton = self.steps + 1, self.newton + its
        if not old.filled and new.filled:
            self.t_fill = old.t + getattr(new, "fill_fraction", 1.0) * dt
        self.records.append(self._record(new, f, F))

    def _grow(self, dt: float, change: float) -> float:
        return float(np.clip(dt * min(2.0, 0.9 / max(change, 1e-12)), self.num.dt_min, self.num.dt_max))

    def _shrink(self, dt, why, s):
        """A quarter of ``dt``, or an error naming the time if that is below dt_min."""
        if dt <= self.num.dt_min * 1.0001:
            raise RuntimeError(f"1D model: time step below dt_min = {self.num.dt_min:g} s at "
                               f"t = {s.t:.6g} s" + (f" ({why})" if why else ""))
        return max(dt / 4, self.num.dt_min)  # noqa: the caller counts the rejection

    def _change(self, s: State, new: State) -> float:
        """Largest change of the step relative to what the tolerance allows (1: at the limit).

        Measured on the state variables (density, orientation, gap, front); the velocity
        is algebraic (quasi-static momentum) and may jump, e.g. at first contact.
        """
        tol = self.num.change_tolerance
        return max(float(np.max(np.abs(np.log(new.rho / s.rho)))),
                   float(np.max(np.abs(new.A - s.A))),
                   abs(new.h - s.h) / s.h,
                   abs(new.X - s.X) / s.X) / tol

    def _record(self, s: State, f, F: float = 0.0) -> Record:
        m = self.model
        dx = np.diff(s.x)
        xc = 0.5 * (s.x[1:] + s.x[:-1])
        w = s.rho * dx
        A_avg = (s.A * w[:, None]).sum(axis=0) / w.sum()
        if f is None:
            zero = np.zeros_like(dx)
            fc = fm = ff = 0.0
            mold, friction_part = zero, 0.0
        else:
            W = m.width
            fc = W * float(np.sum(f.p * f.dx))
            fm = W * float(np.sum(f.matrix_zz * f.dx))
            ff = W * float(np.sum(f.fiber_zz * f.dx))
            mold = f.mold_pressure
            # friction-borne part: -sigma_xx is the integral of the friction from the front
            friction_part = W * float(np.sum(-f.sigma_xx * f.dx))
        return Record(s.t, s.h, s.hdot, F, s.X, self.press.mode, self.temperature.average, A_avg,
                      fc, fm, ff, friction_part, xc, dx, s.rho.copy(), 0.5 * (s.v[1:] + s.v[:-1]),
                      mold.copy(), s.A[:, 0].copy())


def run(case, progress: bool = True) -> Result:
    """Solve the 1D model of ``case`` from first contact to ``end_after_switch``."""
    if case.fibers.initial_orientation != "planar_isotropic":
        from foamsmc.errors import InputError
        raise InputError("the 1D model starts from planar isotropic fibers; an orientation "
                         "file is for smcFoam (foamsmc build-case)", file=case.file,
                         key="fibers.initial_orientation")
    return OneDSolver(case, progress).run()
