"""libsmc's press controller (solver/libsmc/pressController, driven by the smcPressController
utility) against foamsmc/press.py: both built from the same case's press section (smcFoam's
constant/pressProperties rendered by foamsmc.foam.build), fed the same inputs, compared
wherever the two implement the same law (docs/press.md, "One specification, two
implementations"):

- velocity mode: the profile's speed at the gap, linear between the pairs, constant beyond
  its ends;
- the switch: hdot_m is the profile speed at the gap of the switch, the speed of the switch step
  carries into force control, the switch step lands on the crossing of F_max;
- pi_paper: explicit in the history, so the speeds of any force history agree;
- pi and exact (per control period): the PI law and the dead-beat root F = F_max at the end of
  the next period, on plants whose force is the linear model libsmc predicts it with (there the
  prediction is the force, so the per-period speeds must agree);
- exact (forceConstraint yes): the trial speeds of libsmc's per-step constraint converge to the
  root F = F_max at which press.py's constraint is zero.

What differs by design is said where it matters: smcFoam predicts the force at the end of the
next period from a linear model (the 1D model re-solves the period for the speed), limits a
period's speed change to a factor 4 and a trial's to a factor 2, and switches at
F >= (1 - switchTolerance) F_max with switchTolerance 1e-3, never on the first step of a run
(the 1D model switches at F >= (1 - 1e-4) F_max once it has cut the step to land there).
"""

import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from foamsmc.config.case import load_case
from foamsmc.foam.build import render
from foamsmc.press import Controller

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "cases" / "press_rheometer_75.yaml"     # F_max 4400 kN, -1 mm/s, T_c 10 ms
SWITCH_TOLERANCE = 1e-3       # pressController's default switchTolerance (not in the template)

pytestmark = pytest.mark.skipif(not (ROOT / "build" / "bin" / "smcPressController").exists()
                                and not os.environ.get("FOAMSMC_REQUIRE_SMCFOAM"),
                                reason="smcPressController is not built (./Alltest builds it)")


class CppPress:
    """smcPressController on a folder holding the case's constant/pressProperties (plus
    ``extra`` entries), one call per line through pipes: ``press(call, *numbers)`` returns
    (value, speed, mode, switch time, hdot_m, constrained)."""

    def __init__(self, folder: Path, case, extra: str = ""):
        (folder / "constant").mkdir(parents=True)
        text = render(case)["constant/pressProperties"]
        (folder / "constant" / "pressProperties").write_text(text + extra)
        self.log = folder / "log"
        cmd = ("source etc/openfoam.sh && setup_openfoam >/dev/null && "
               f"exec smcPressController '{folder}'")
        with open(self.log, "w") as err:
            self.proc = subprocess.Popen(["bash", "-c", cmd], cwd=ROOT, stdin=subprocess.PIPE,
                                         stdout=subprocess.PIPE, stderr=err, text=True,
                                         bufsize=1)

    def __call__(self, call: str, *numbers):
        words = [f"{x:.17g}" if isinstance(x, float) else str(x) for x in numbers]
        self.proc.stdin.write(" ".join([call, *words]) + "\n")
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            self.proc.wait()
            raise RuntimeError(f"smcPressController ended (exit {self.proc.returncode}):\n"
                               + self.log.read_text())
        v, speed, mode, t_switch, hdot_m, constrained = line.split()
        return float(v), float(speed), mode, float(t_switch), float(hdot_m), constrained == "1"

    def close(self):
        self.proc.stdin.close()
        assert self.proc.wait(timeout=30) == 0, self.log.read_text()
        self.proc.stdout.close()


@pytest.fixture
def press(tmp_path):
    """press(case, extra="") -> a running CppPress; closed (and its exit checked) at the end."""
    started = []

    def make(case, extra=""):
        started.append(CppPress(tmp_path / f"press{len(started)}", case, extra))
        return started[-1]

    yield make
    for p in started:
        p.close()


def case(*overrides):
    return load_case(CASE, list(overrides))


def secant_root(g, u0, tol=1e-14, maxiter=60):
    """Root of g(u) by secant steps from u0 (the roots here are simple, g linear or nearly)."""
    u1 = 0.98 * u0
    g0, g1 = g(u0), g(u1)
    for _ in range(maxiter):
        if abs(g1) < tol or g1 == g0 or abs(u1 - u0) < 1e-15 * abs(u1):
            return u1
        u0, u1, g0 = u1, u1 - g1 * (u1 - u0) / (g1 - g0), g1
        g1 = g(u1)
    raise AssertionError(f"no root: g({u1}) = {g1}")


# --------------------------------------------------------------------------- velocity mode

@pytest.mark.parametrize("pairs", [
    ["[8 mm, -3 mm/s]", "[5 mm, -1 mm/s]", "[2 mm, -0.5 mm/s]", "[1 mm, -0.2 mm/s]"],
    ["[6 mm, -0.7 mm/s]"],
])
def test_velocity_mode_speed_is_the_profile_speed(press, pairs):
    """Before the switch both close at the profile's speed at the gap of the step's start:
    linear in the gap between the (gap, speed) pairs and constant beyond the profile's ends
    (numpy.interp in press.py, its own loop in libsmc), for gaps above, on, between and below
    the pairs, called directly and as the speed the controller chooses after each step."""
    c = case(f"press.profile=[{', '.join(pairs)}]")
    ctl = Controller.from_case(c.press)
    cpp = press(c)
    gaps = np.concatenate([np.linspace(0, 12e-3, 241), [g for g, _ in c.press.profile],
                           [9.99e-3, 1e-9, -1e-3]])
    got = np.array([cpp("profile", float(h))[0] for h in gaps])
    want = np.array([ctl.profile.speed(h) for h in gaps])
    print(f"\nprofile of {len(pairs)} pair(s): {np.max(np.abs(got / want - 1)):.1e}")
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=0)

    # as the speed of the next step, while F stays below F_max (press.py's constraint is its root)
    h, t, dt = c.geometry.stack_height, 0.0, 1e-3
    assert cpp("start", t, h)[1] == pytest.approx(ctl.profile.speed(h), rel=1e-12)
    F_max, worst = c.press.max_force, 0.0
    for k in range(40):
        hdot = ctl.profile.speed(h)
        t, h = t + dt, h + 100 * hdot * dt           # a gap sequence across the pairs
        _, speed, mode, *_ = cpp("step", t, dt, h, 0.5 * F_max * k / 40)
        assert mode == "velocity"
        worst = max(worst, abs(ctl.constraint(h, speed, 0.0, dt)))
    assert worst < 1e-12


# --------------------------------------------------------------------------- the switch

def test_switch_lands_on_the_crossing_and_carries_the_profile_speed(press):
    """On a force rising linearly in time the switch step lands on the crossing of F_max
    (smcFoam predicts it from the last step's dF/dt; the 1D model cuts the overshooting step by
    its secant, which on a linear rise is the same crossing); at the switch hdot_m is the profile
    speed at the gap there (press.py Controller.switch) and the switch step's speed carries into
    force control (pi_paper's first period keeps it: eps = 0 at the switch)."""
    c = case("press.controller=pi_paper",
             "press.profile=[[10 mm, -2 mm/s], [4 mm, -1 mm/s], [0 mm, -1 mm/s]]")
    ctl = Controller.from_case(c.press)
    cpp = press(c)
    F_max, t_cross = c.press.max_force, 0.0371
    t, h = 0.0, c.geometry.stack_height
    cpp("start", t, h)
    while True:
        hdot = ctl.profile.speed(h)
        dt = cpp("deltaT", t, 4e-3)[0]
        t, h = t + dt, h + hdot * dt
        _, speed, mode, t_switch, hdot_m, _ = cpp("step", t, dt, h, F_max * t / t_cross)
        if mode == "force":
            break
        assert t < t_cross
    ctl.switch(h, hdot)
    assert t_switch == pytest.approx(t_cross, rel=1e-12)
    assert hdot_m == pytest.approx(ctl.hdot_m, rel=1e-12)
    assert speed == pytest.approx(ctl.paper_speed(c.press.control_period), rel=1e-12)


def test_switch_condition(press):
    """libsmc switches at the first step whose force reaches (1 - switchTolerance) F_max, not on
    the first step of a run (which carries the impulsive start of the charge). The 1D model's
    threshold is 1e-4 below F_max (foamsmc/oned/solver.py), after cutting the step to land
    within 0.1 % above it: a step ending between 0.999 and 0.9999 F_max switches smcFoam and
    not the 1D model, which lands closer. Not the same tolerance; both switch on reaching F_max."""
    c = case()
    F_max, h, dt = c.press.max_force, c.geometry.stack_height, 1e-3
    cpp = press(c)
    cpp("start", 0.0, h)
    assert cpp("step", dt, dt, h - 1e-6, 1.2 * F_max)[2] == "velocity"      # the first step
    fractions = [0.5, 0.99, 0.9989, 1 - 0.999 * SWITCH_TOLERANCE]
    for k, f in enumerate(fractions):
        t = (k + 2) * dt
        mode, t_switch = cpp("step", t, dt, h - (k + 2) * 1e-6, f * F_max)[2:4]
        assert mode == ("force" if f >= 1 - SWITCH_TOLERANCE else "velocity")
    assert t_switch == pytest.approx(len(fractions) * dt + dt, rel=1e-12)


# --------------------------------------------------------------------------- force control

def closed_loop(cpp, c, plant, dt_max, periods):
    """Both controllers on the same plant F = plant(t, h, hdot), press.py's choosing the speed.

    The time steps are libsmc's (limitDeltaT: landing on the switch and the period ends; the
    solver's step is the same input to both). press.py acts as the 1D model does: the profile
    speed until the switch (the step at which libsmc's test switches), then per control period
    the root of its constraint g(hdot, F_end) with F_end the plant's force at the period's end,
    accepting every step. Returns (t, hdot of press.py, hdot of libsmc) after every step."""
    ctl, T_c, F_max = Controller.from_case(c.press), c.press.control_period, c.press.max_force
    t, h = 0.0, c.geometry.stack_height
    hdot = ctl.profile.speed(h)
    cpp("start", t, h)
    rows, first, t_end = [], True, math.inf
    while t < t_end - 1e-9 * T_c:
        dt = cpp("deltaT", t, dt_max)[0]
        t, h = t + dt, h + hdot * dt
        F = plant(t, h, hdot)
        _, speed, mode, *_ = cpp("step", t, dt, h, F)
        if ctl.mode == "velocity":
            if not first and F >= (1 - SWITCH_TOLERANCE) * F_max:
                ctl.switch(h, hdot)
                t_end, period_end = t + periods * T_c, t
            else:
                hdot = ctl.profile.speed(h)
            first = False
        else:
            ctl.accept(hdot, F, dt)
        if ctl.mode == "force" and t >= period_end - 1e-8 * T_c:
            t0, h0 = t, h
            hdot = secant_root(lambda u: ctl.constraint(h0, u, plant(t0 + T_c, h0 + u * T_c, u),
                                                        T_c), hdot)
            period_end = t + T_c
        assert mode == ctl.mode
        rows.append((t, hdot, speed))
    assert ctl.mode == "force"
    return np.array(rows)


def speed_error(rows) -> float:
    """Largest difference of the two controllers' speeds relative to the largest speed."""
    return float(np.max(np.abs(rows[:, 2] - rows[:, 1])) / np.max(np.abs(rows[:, 1])))


def compaction_plant(c, viscous: bool, wobble=0.0):
    """F = G hdot + beta (h_s - h) + wobble: a viscous force proportional to the speed (G < 0)
    and a compaction force rising as the gap closes (beta > 0: dF/dt = -beta hdot at a held
    speed, 10 % of F_max per period at the profile speed v0), F = F_max at the profile speed and
    the gap h_s (G = F_max/v0 or 0). Its force is libsmc's linear model of the next period's force: with viscous, the
    proportional model (dF/dhdot = F/hdot at the switch, then the measured jump G; the drift
    scaled with the speed); without, the secant model (G = 0: dF_1/dhdot_1 = dF/dt T_c/hdot,
    libsmc's start at the switch). ``wobble``: a force oscillation of this fraction of F_max
    that no linear model predicts."""
    F_max, T_c = c.press.max_force, c.press.control_period
    v0 = c.press.profile[-1][1]
    beta = 0.1 * F_max / (abs(v0) * T_c)
    G = F_max / v0 if viscous else 0.0
    F0 = F_max - G * v0                          # the compaction force at the switch
    h_s = c.geometry.stack_height - 0.5 * F_max / beta     # F = F_max / 2 at the start

    def plant(t, h, hdot):
        return G * hdot + F0 + beta * (h_s - h) + wobble * F_max * math.sin(2 * math.pi * t / 0.013)
    return plant


@pytest.mark.parametrize("dt_max", [1e-2, 2.5e-3])
def test_pi_paper_speeds_agree_on_any_force_history(press, dt_max):
    """The paper's discrete law, hdot_{l+1} = hdot_l + P_p eps_l + P_i (sum (eps_i/2) dt +
    eps_l T_c/2), eps = (F_max - F)/F_max hdot_m, is explicit in the accepted history, so both
    choose the same speed for every period of any force history: here the compaction plant with
    an oscillation no model predicts, one and four steps per control period, with the paper's
    gains and others (P_p != P_i: a swap would show). The same arithmetic: to 1e-12."""
    for gains in ([], ["press.P_p=0.8", "press.P_i=5"]):
        c = case("press.controller=pi_paper", *gains)
        rows = closed_loop(press(c), c, compaction_plant(c, True, wobble=0.03), dt_max, 12)
        print(f"\npi_paper {gains}: {speed_error(rows):.1e}")
        assert speed_error(rows) < 1e-12
        assert np.ptp(rows[-12:, 1]) > 0.02 * abs(rows[0, 1])       # the speed does move


@pytest.mark.parametrize("sensitivity", ["proportional", "secant"])
def test_pi_speeds_agree_where_the_force_is_libsmcs_model(press, sensitivity):
    """The continuous PI, hdot = hdot_m (I + T_c e/T_i + K_p e) with e = (F_max - F)/F_max at the
    end of the period and I += dt e/T_i over each step. press.py solves it with the period's
    actual end force (the 1D model re-solves the period); libsmc with the force its linear model
    predicts. On a plant whose force is that model the prediction is exact and the speeds must
    agree (to 1e-9: the same law, different arithmetic). A plant with a force the model does not
    predict (the wobble) makes them differ by design: that is checked to fail, so that the
    agreement is not trivial. The gains keep the press closing: the secant model keeps the sign
    of F/hdot, so once a PI opens the mold its model is no longer the plant (by design)."""
    c = case("press.controller=pi", f"numerics.foam.press_sensitivity={sensitivity}",
             "press.pi.K_p=1", "press.pi.T_i=200 ms")
    viscous = sensitivity == "proportional"
    rows = closed_loop(press(c), c, compaction_plant(c, viscous), 2.5e-3, 10)
    print(f"\npi, {sensitivity}: {speed_error(rows):.1e}", end="")
    assert speed_error(rows) < 1e-9
    assert np.ptp(rows[-40:, 1]) > 0.05 * abs(rows[0, 1])
    rows = closed_loop(press(c), c, compaction_plant(c, viscous, wobble=0.01), 2.5e-3, 10)
    print(f"; with the wobble {speed_error(rows):.1e}")
    assert speed_error(rows) > 1e-4


def test_exact_per_period_speed_is_the_root_where_the_force_is_libsmcs_model(press):
    """exact with forceConstraint no: dead-beat control, the speed for which F = F_max at the
    end of the next period. press.py's constraint is -e at the period's end force and the 1D
    model finds its root; libsmc solves its linear model of that force. On the viscous
    compaction plant (the proportional model's) they agree to 1e-9 over ten periods. (libsmc
    limits a period's change to a factor 4; the 1D model does not: a force of compaction alone,
    where the root is hdot = 0, is where they part by design.)"""
    c = case("press.controller=exact")
    rows = closed_loop(press(c, "forceConstraint no;\n"), c, compaction_plant(c, True), 2.5e-3, 10)
    print(f"\nexact per period: {speed_error(rows):.1e}")
    assert speed_error(rows) < 1e-9
    assert abs(rows[-1, 1]) < 0.5 * abs(rows[0, 1])


@pytest.mark.parametrize("n", [1.0, 0.3, 2.0])
def test_exact_constraint_converges_to_the_root(press, n):
    """exact with forceConstraint yes (smcFoam's default): within a time step libsmc's
    constrain() proposes trial speeds from the forces converged at the previous ones (secant,
    slope within 0.1 to 1 F/hdot, a factor 2 per trial at most, regula falsi once bracketed);
    press.py states the step as g = (F - F_max)/F_max = 0. On static plants F = A_k |hdot|^n
    (Newtonian n = 1, shear-thinning 0.3, and n = 2, where the slope is limited and the bracket
    does the work), A_k changing from step to step, the trials converge to the root of press.py's
    constraint, hdot = -(F_max/A_k)^(1/n), to 1e-9 with a tight constraintTolerance. (smcFoam's
    default 2e-3 stops within 0.2 % of F_max; where each step starts, from the last step's
    speed less its miss over the slope, is libsmc's alone: the 1D model solves the period.)"""
    c = case("press.controller=exact")
    ctl = Controller.from_case(c.press)
    cpp = press(c, "constraintTolerance 1e-13;\nmaxTrials 200;\n")
    F_max, dt = c.press.max_force, 1e-3
    t, h = 0.0, c.geometry.stack_height
    hdot = cpp("start", t, h)[0]
    for f in (0.3, 0.7, 1.0):                                # velocity mode up to the switch
        t, h = t + dt, h + hdot * dt
        _, hdot, mode, _, _, constrained = cpp("step", t, dt, h, f * F_max)
    assert mode == "force" and constrained
    ctl.switch(h, hdot)
    trials, worst = [], 0.0
    for k in range(1, 9):
        A = F_max / abs(2e-3 * (0.6 + 0.1 * k * (-1) ** k)) ** n
        root = -(F_max / A) ** (1 / n)
        assert abs(ctl.constraint(h, root, A * abs(root) ** n, dt)) < 1e-14
        u = hdot
        for trial in range(200):
            u_next = cpp("trial", k + 3, u, A * abs(u) ** n)[0]
            if u_next == u:
                break
            u = u_next
        trials.append(trial + 1)
        worst = max(worst, abs(u / root - 1))
        assert u == pytest.approx(root, rel=1e-9), (k, trials)
        t, h = t + dt, h + u * dt
        hdot = cpp("step", t, dt, h, A * abs(u) ** n)[1]
        ctl.accept(u, A * abs(u) ** n, dt)
    print(f"\nn = {n}: {worst:.1e}, trials per step {trials}")
