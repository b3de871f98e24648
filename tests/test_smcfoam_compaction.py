"""smcFoam's compressible SMC against exact solutions on the tiny strip: the card's
compaction EOS, Newtonian isothermal paste (eta = D1/2), no fiber stress.

- model.md §6.4, the charge filling the whole mold: the mold pressure is
  p_EOS(ln(h/h0)) + (4/3) eta |hdot|/h everywhere, and no SMC leaves.
- A frictionless strip that compacts while it spreads. Uniform in x: with sigma_xx = 0 at the
  free front, -p + (2/3) eta (2 D_xx - D_zz) = 0, so D_xx = 3p/(4 eta) + D_zz/2 with
  D_zz = hdot/h, the Hencky strain E = ln(rho0/rho) follows dE/dt = D_xx + D_zz, the stack
  length dX/dt = D_xx X and the press force F = W X (p - (2/3) eta (2 D_zz - D_xx)) with
  p = p_EOS(E): an ODE (scipy), independent of both the 3D and the 1D model.
- Force control of a compacting charge (friction- and compaction-borne force): smcFoam's press
  with the secant sensitivity against the 1D model's exact control, which re-solves the flow.
"""

import shutil
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from foamsmc.config.case import load_case
from foamsmc.foam import build_case, run_case
from foamsmc.foam.post import read_press_dat
from foamsmc.oned import run as run_oned

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "tests" / "cases" / "tiny_strip.yaml"
PASTE = ["material.viscosity.n=1", "material.viscosity.alpha1=0",
         "material.fibers.volume_fraction=1e-9"]

pytestmark = pytest.mark.skipif(
    shutil.which("blockMesh") is None and not Path("/usr/bin/blockMesh").exists(),
    reason="OpenFOAM is not installed (./Alltest installs it and builds smcFoam)")


def run(d: Path, *overrides):
    case = load_case(CASE, [*PASTE, *overrides])
    build_case(case, d)
    run_case(d, progress=False)
    return case, read_press_dat(d / "postProcessing" / "press.dat")


def test_full_mold_compaction_follows_the_eos(tmp_path):
    """model.md §6.4: the sensors read p_EOS(ln(h/h0)) + (4/3) eta |hdot|/h within 2 %
    once the flow has started from rest (after 2 ms, 4 % of the run), and the SMC's mass
    stays."""
    case, p = run(tmp_path / "full", "geometry.stack_length=200 mm",
                  "numerics.foam.vent_open_to_end=0")
    g, eta = case.geometry, case.material.viscosity.D1 / 2
    assert g.stack_length == g.tool_length
    h, hdot = p["h"], p["hdot"]
    E = np.log(h / g.stack_height)
    exact = case.material.eos.pressure_of_strain(E) + 4 / 3 * eta * np.abs(hdot) / h
    started = p["t"] > 2e-3
    errs = {n: np.abs(p[f"p_{n}"][started] / exact[started] - 1).max() for n in g.sensors}
    mass = np.abs(p["smcMass"] / p["smcMass"][0] - 1).max()
    print(f"\n6.4 smcFoam: rho/rho0 up to {np.exp(-E[-1]):.4f}, EOS pressure "
          f"{exact[-1] / 1e3:.1f} kPa at the end; sensor errors "
          + ", ".join(f"{n} {e:.2e}" for n, e in errs.items()) + f"; mass {mass:.1e}")
    assert E[-1] < -0.01                                  # compacted by more than 1 %
    assert max(errs.values()) < 0.02
    assert mass < 1e-3


def test_viscosity_of_a_compacting_charge_takes_the_deviatoric_rate(tmp_path):
    """The full mold compacting at 1 mm/s, the card's shear-thinning paste (n = 0.385),
    isothermal (alpha1 = 0): nothing flows along the gap, D = diag(0, 0, du_z/dz), and every
    cell's viscosity (clear of the vent; outer iterations converged to 1e-8 in force) is the
    card's at the equivalent shear rate sqrt(2 D':D') = sqrt(4/3) |du_z/dz| (docs/model.md
    1.1), to 1e-6, du_z/dz the cell's Gauss gradient of the written U (u_z = hdot z/h within
    3e-6). sqrt(2 D:D) = sqrt(2) |du_z/dz| would give a viscosity 8 % lower at this rate."""
    from foamsmc.foam.fields import read_cells

    d = tmp_path / "full_shear_thinning"
    case = load_case(CASE, ["material.viscosity.alpha1=0", "material.fibers.volume_fraction=1e-9",
                            "geometry.stack_length=200 mm", "numerics.foam.vent_open_to_end=0",
                            "output.max_time=25 ms", "numerics.foam.force_tolerance=1e-8",
                            "numerics.foam.outer_correctors=200"])
    build_case(case, d)
    run_case(d, progress=False)
    p = read_press_dat(d / "postProcessing" / "press.dat")
    visc, foam = case.material.viscosity, case.numerics.foam
    assert visc.n < 0.5
    cells = read_cells(d, ("mu", "T", "U"))
    assert cells.time == pytest.approx(p["t"][-1])
    nz, nx = foam.cells_z, foam.cells_x
    # blockMesh's order: x fastest, then z
    x, z = (cells.centroids[:, k].reshape(nz, nx) for k in (0, 2))
    assert np.all(np.diff(x, axis=1) > 0) and np.all(np.diff(z, axis=0) > 0)
    mu, T = (cells.fields[n].reshape(nz, nx) for n in ("mu", "T"))
    uz = cells.fields["U"][:, 2].reshape(nz, nx)
    # Gauss gradient on the uniform column: face values, the molds' 0 and hdot at the ends
    faces = np.vstack([np.zeros(nx), (uz[1:] + uz[:-1]) / 2, np.full(nx, p["hdot"][-1])])
    rate = np.abs(np.diff(faces, axis=0)) / (p["h"][-1] / nz)
    exact = visc(np.sqrt(4 / 3) * rate, T)
    total = visc(np.sqrt(2) * rate, T)
    far = x < 0.75 * case.geometry.tool_length    # the vent lets the air by along x
    err = np.abs(mu / exact - 1)[far].max()
    kinematic = np.abs(rate * p["h"][-1] / abs(p["hdot"][-1]) - 1)[far].max()
    print(f"\nviscosity of the compacting charge at t = {cells.time} s: within {err:.1e} of the "
          f"card at sqrt(2 D':D') (the rate within {kinematic:.1e} of |hdot|/h); sqrt(2 D:D) "
          f"would give {np.mean(total / exact) - 1:+.3f}")
    assert kinematic < 1e-4
    assert np.mean(exact / total) - 1 > 0.02               # the two rates are told apart
    assert err < 1e-6


def compacting_squeeze(case, t_out: np.ndarray) -> np.ndarray:
    """Press force (N) of the uniformly compacting frictionless strip (module docstring), with
    the fiber stress if the card has one: sigma_xx = -p + V_xxxx D_xx + V_xxzz D_zz = 0 and
    the mold pressure p - V_zzxx D_xx - V_zzzz D_zz (model.md §1.4), A of 6.1 at the
    stretch a = X/X0 (closure-free)."""
    g, eos, fibers = case.geometry, case.material.eos, case.material.fibers
    eta = case.material.viscosity.D1 / 2
    eta2 = fibers.eta2_ratio * eta if fibers.volume_fraction > 1e-6 else 0.0
    hdot = case.press.profile[0][1]                      # velocity control throughout
    h0, X0 = g.stack_height, g.stack_length

    def state(t, y):
        E, X = y
        Dzz = hdot / (h0 + hdot * t)
        p = float(eos.pressure_of_strain(E)) if E < 0 else 0.0
        a = X / X0
        Axx, Axxxx = a / (a + 1), a * (2 * a + 1) / (2 * (a + 1) ** 2)
        Dxx = (p + 2 * eta * Dzz / 3) / (4 * eta / 3 + eta2 * (Axxxx - Axx / 3))
        mold = p + (2 * eta / 3 + eta2 * Axx / 3) * Dxx - 4 * eta * Dzz / 3
        return Dzz, Dxx, mold

    def rhs(t, y):
        Dzz, Dxx, _ = state(t, y)
        return [Dxx + Dzz, Dxx * y[1]]

    sol = solve_ivp(rhs, (0, t_out.max()), [0.0, X0], dense_output=True,
                    rtol=1e-10, atol=1e-14, max_step=1e-4)
    return np.array([g.tool_width * sol.sol(t)[1] * state(t, sol.sol(t))[2] for t in t_out])


def test_compacting_squeeze_against_the_exact_ode(tmp_path):
    """The strip compacts while it spreads (the 1D model's problem with plug flow exact):
    press force within 3.5 % of the ODE once started (after 2 ms: the run starts from the
    incompressible potential flow, 4 times the compacting force), SMC mass within 1e-4 (the
    phase fraction in every outer iteration: once per step it drifts by 5.7e-4). Its front
    never reaches the tool's end, so no step exceeds max_delta_t (max_delta_t_filled, set
    larger, applies only once the tool is filled)."""
    case, p = run(tmp_path / "squeeze", "material.friction.lambda=0 Pa s/m",
                  "numerics.foam.max_delta_t_filled=20 ms")
    t = p["t"]
    assert p["X"].max() < case.geometry.tool_length
    assert np.diff(t).max() <= 1.01 * case.numerics.foam.max_delta_t    # (write-time rounding)
    exact = compacting_squeeze(case, t)
    started = t > 2e-3
    err = p["F"][started] / exact[started] - 1
    mass = np.abs(p["smcMass"] / p["smcMass"][0] - 1).max()
    incompressible = 4 * case.material.viscosity.D1 / 2 * 1e-3 * case.geometry.tool_width \
        * case.geometry.stack_length / case.geometry.stack_height
    print(f"\ncompacting squeeze: force {p['F'][-1]:.0f} N against the ODE's {exact[-1]:.0f} N "
          f"(incompressible: {incompressible:.0f} N at the start); max error "
          f"{np.abs(err).max():.2e} over {started.sum()} steps after 2 ms (first step "
          f"{p['F'][0] / exact[0] - 1:+.2f}); mass {mass:.1e}")
    assert exact[0] < 0.3 * incompressible                # the compaction matters here
    assert np.abs(err).max() < 0.035
    assert mass < 1e-4          # 5.7e-4 with the phase fraction once per step


def test_compacting_squeeze_with_the_fiber_stress(tmp_path):
    """The same with the card's fibers (eta2/eta ~ 2490): the fibers resist the spreading, so
    the charge compacts rather than flows, and half the force is the fiber stress. Within 3 %
    of the ODE after 5 ms, 0.5 % at the end (50 ms). With U's relaxation (0.7) applied to the
    fiber stress's stabilisation as well, the outer iterations stopped 12 % low at the end."""
    case, p = run(tmp_path / "fibers", "material.friction.lambda=0 Pa s/m",
                  "material.fibers.volume_fraction=0.23")
    t = p["t"]
    exact = compacting_squeeze(case, t)
    err = p["F"] / exact - 1
    paste = compacting_squeeze(load_case(CASE, [*PASTE, "material.friction.lambda=0 Pa s/m"]), t)
    print(f"\ncompacting squeeze with fibers: force {p['F'][-1]:.0f} N against the ODE's "
          f"{exact[-1]:.0f} N (paste alone {paste[-1]:.0f} N); error {err[-1]:+.2e} at the end, "
          f"max {np.abs(err[t > 5e-3]).max():.2e} after 5 ms, {np.abs(err[1:]).max():.2e} after "
          f"the first step")
    assert case.material.fibers.eta2_ratio > 2000 and exact[-1] > 1.5 * paste[-1]
    assert np.abs(err[t > 5e-3]).max() < 0.03
    assert abs(err[-1]) < 0.005
    assert np.abs(err[1:]).max() < 0.05


def test_temperature_stays_between_the_initial_and_the_mold_temperature(tmp_path):
    """The energy equation has no source (no viscous heating, no compression work): T must stay
    between the coldest initial temperature and the mold's (maximum principle) while the card's
    SMC compacts, flows and heats for 0.5 s (Cross-WLF, fibers). With linearUpwind for
    div(rhoCpPhi,T) the compaction's vertical flow through the steep pre-heated profile
    undershot to 22.3 degC here (to 15 degC in the 25 % trial); vanLeer is bounded."""
    from foamsmc.foam.fields import read_cells, write_times

    case = load_case(CASE, ["output.max_time=0.5 s", "numerics.foam.write_interval=0.1 s"])
    d = build_case(case, tmp_path / "heated")
    run_case(d, progress=False)
    T0, TM = case.process.initial_temperature, case.process.mold_temperature
    times = write_times(d, ("T", "alpha.smc"))
    lo = hi = None
    for t in times:
        c = read_cells(d, ("T", "alpha.smc"), t)
        T = c.fields["T"][c.fields["alpha.smc"] > 0.5]
        lo = T.min() if lo is None else min(lo, T.min())
        hi = T.max() if hi is None else max(hi, T.max())
    print(f"\nT in the SMC over {times[0]}..{times[-1]} s: {lo - 273.15:.3f} .. "
          f"{hi - 273.15:.3f} degC (initial {T0 - 273.15:g}, mold {TM - 273.15:g})")
    assert len(times) >= 5 and hi - lo > 30.0          # it did heat
    assert lo >= T0 - 1e-3 and hi <= TM + 1e-3


def test_force_control_of_a_compacting_charge_with_the_secant_sensitivity(tmp_path):
    """Switch at 2 kN (32 ms), exact control with a 10 ms period to 150 ms: the force is
    compaction pressure held by friction, so it answers the closing speed through the
    density's drift, not in proportion. With numerics.foam.press_sensitivity=secant the
    force is within 1.5 % of F_max from 5 periods after the switch on (0.84 %), and the gap
    follows the 1D model's exact control within 5 % of its closing after the switch (0.19 um
    of 14.7 um; the proportional model drifts to 21 % above F_max and 6 um below)."""
    overrides = ["press.max_force=2 kN", "output.max_time=150 ms"]
    case, p = run(tmp_path / "secant", *overrides, "numerics.foam.press_sensitivity=secant")
    oned = run_oned(load_case(CASE, [*PASTE, *overrides]), progress=False)
    t1, h1 = oned.series("t"), oned.series("h")
    # the switch: the last step in velocity mode, cut to land on F_max
    assert oned.t_switch == pytest.approx(p["t"][np.argmax(p["mode"] == "force") - 1], abs=1e-3)
    settled = p["t"] > oned.t_switch + 0.05
    errF = np.abs(p["F"][settled] / case.press.max_force - 1).max()
    closing = np.interp(oned.t_switch, t1, h1) - h1[-1]
    errh = np.abs(p["h"][settled] - np.interp(p["t"][settled], t1, h1)).max()
    print(f"\nsecant force control: switch {oned.t_switch * 1e3:.1f} ms, force within {errF:.1e} "
          f"of F_max, gap within {errh * 1e9:.0f} nm of the 1D model's ({closing * 1e9:.0f} nm "
          f"closed after the switch); end hdot {p['hdot'][-1] * 1e3:.4f} mm/s "
          f"(1D {oned.series('hdot')[-1] * 1e3:.4f})")
    assert errF < 0.015
    assert errh < 0.05 * closing


def test_a_compacting_charge_stays_full(tmp_path):
    """The compacting strip with the card's friction: where the conserved SMC mass of a full
    cell falls below its EOS density rho1(p) (the pressure equation's mismatch when the outer
    iterations stop), the density takes the difference and the cell stays full; sharing that
    mass as alpha1 < 1 would put incompressible air inside the charge. At the end every cell
    behind the front region is full to round-off, and the log reports the cells so kept (on
    this strip some in most steps)."""
    from foamsmc.foam.fields import read_cells

    d = tmp_path / "full"
    case, p = run(d)
    cells = read_cells(d, ("alpha.smc",))
    assert cells.time == pytest.approx(p["t"][-1])
    dx = case.geometry.tool_length / case.numerics.foam.cells_x
    behind = cells.centroids[:, 0] < p["X"][-1] - 3 * dx
    alpha = cells.fields["alpha.smc"][behind]
    kept = [int(line.split()[-5]) for line in (d / "log.smcFoam").read_text().splitlines()
            if line.endswith("full cells kept full")]
    print(f"\ncompacting charge: alpha behind the front >= {alpha.min():.12f} in {behind.sum()} "
          f"cells; full cells kept full in {sum(k > 0 for k in kept)} of {len(kept)} steps "
          f"(at most {max(kept)})")
    assert len(kept) == len(p["t"])
    assert max(kept) > 0                       # the correction acted
    assert alpha.min() >= 1 - 1e-9


def test_the_press_holds_its_force_on_a_full_mold(tmp_path):
    """The hold: the charge fills the whole mold, the press switches at 20 kN and holds it
    for 0.1 s with the vent shut for the paste (vent_open_to_end 0, the default with
    compaction). The exact press solves each step's closing speed with the outer iterations
    (the force constraint): from three control periods after the switch the force is within
    1 % RMS and 3 % of F_max at every step, the closing speed slows to rest without
    reversing, every sensor reads F_max/(L W), the gap matches the 1D model's exact control
    and the SMC stays in the mold (mass balance 1e-4, vent loss < 0.1 %)."""
    from foamsmc.foam.post import force_hold

    overrides = ["geometry.stack_length=200 mm", "press.max_force=20 kN",
                 "output.end_after_switch=0.1 s", "output.max_time=1 s"]
    case, p = run(tmp_path / "hold", *overrides)
    assert case.numerics.foam.vent_open_to_end == 0
    g, pr = case.geometry, case.press
    ts = p["t"][np.argmax(p["mode"] == "force")]
    hold = force_hold(p, pr.max_force, pr.control_period)
    nominal = pr.max_force / (g.tool_length * g.tool_width)
    sensors = np.array([p[f"p_{n}"][-1] for n in g.sensors])
    oned = run_oned(load_case(CASE, [*PASTE, *overrides]), progress=False)
    closing = oned.series("h")[0] - oned.series("h")[-1]
    dh = abs(p["h"][-1] - oned.series("h")[-1])
    balance = abs((p["smcMass"][-1] + p["smcOut"][-1]) / p["smcMass"][0] - 1)
    loss = p["smcOut"][-1] / p["smcMass"][0]
    print(f"\nhold of a full mold: switch {ts * 1e3:.1f} ms (1D {oned.t_switch * 1e3:.1f}), force "
          f"{hold['rms']:.1e} RMS, {hold['max']:.1e} max over {hold['steps']} steps; sensors "
          f"{sensors.min() / nominal - 1:+.1e} .. {sensors.max() / nominal - 1:+.1e} of F/(LW); "
          f"gap {dh * 1e9:.0f} nm from the 1D model's ({closing * 1e6:.0f} um closed); mass "
          f"{balance:.1e}, vent {loss:.1e}")
    # ran through the hold, to 0.1 s after the switch (the step before press.dat's first in
    # force control)
    assert p["t"][-1] == pytest.approx(p["t"][np.argmax(p["mode"] == "force") - 1] + 0.1,
                                       rel=1e-9)
    assert hold["rms"] < 0.01 and hold["max"] < 0.03
    assert hold["hdot_sign_changes"] == 0 and abs(p["hdot"][-1]) < 0.01 * abs(p["hdot"][0])
    assert np.abs(sensors / nominal - 1).max() < 0.03
    assert dh < 0.01 * closing
    assert balance < 1e-4 and loss < 1e-3


def test_the_hold_takes_the_steps_of_max_delta_t_filled(tmp_path):
    """In the hold (force control, the tool filled) the steps grow to max_delta_t_filled, here
    four times max_delta_t and beyond the control period (the constrained press decides every
    step), and not before the switch; the run still ends 0.1 s after the switch and every
    sensor reads F_max/(L W) within 2 %. (The force itself creeps to 1 % above F_max here: at
    rest the compacted charge's force rises while the speed, never reversing, falls by about
    half per step, so longer steps hold it less closely: 0.22 % at 2.5 ms. On the trials the
    hold is held within 0.4 % RMS at 25 ms, docs/foam.md.)"""
    f = "numerics.foam"
    case, p = run(tmp_path / "hold", "geometry.stack_length=200 mm", "press.max_force=20 kN",
                  "output.end_after_switch=0.1 s", "output.max_time=1 s",
                  f"{f}.max_delta_t_filled=10 ms", "press.control_period=5 ms")
    g, pr, num = case.geometry, case.press, case.numerics.foam
    force = p["mode"] == "force"
    t_switch = p["t"][np.argmax(force) - 1]
    dt = np.diff(p["t"])
    assert dt[~force[1:]].max() <= 1.01 * num.max_delta_t            # (write-time rounding)
    # (the steps grow by at most 1.2 per step and share the time left to the end equally)
    assert 0.75 * num.max_delta_t_filled < dt[force[1:]].max() <= 1.01 * num.max_delta_t_filled
    assert dt[force[1:]].max() > 1.5 * pr.control_period
    assert p["t"][-1] == pytest.approx(t_switch + 0.1, rel=1e-9)
    nominal = pr.max_force / (g.tool_length * g.tool_width)
    sensors = np.array([p[f"p_{n}"][-1] for n in g.sensors])
    assert np.abs(sensors / nominal - 1).max() < 0.02


def test_the_paper_pi_press_follows_the_oned_model(tmp_path):
    """press.controller pi_paper (the paper's discrete law, explicit in the history) on the
    compacting strip of the secant test: the 3D press acts on its force as the 1D model's on
    its own, so the two force histories after the switch agree within 5 % of F_max RMS (3.4 %;
    both overshoot F_max by ~20 % RMS, the law's own behaviour on this stiff charge). The
    continuous pi runs as well (its 1D model opens the mold, the 3D press does not: 35 %)."""
    overrides = ["press.max_force=2 kN", "output.max_time=150 ms", "press.controller=pi_paper"]
    case, p = run(tmp_path / "pi_paper", *overrides)
    oned = run_oned(load_case(CASE, [*PASTE, *overrides]), progress=False)
    after = p["t"] > oned.t_switch + 0.03
    F1 = np.interp(p["t"][after], oned.series("t"), oned.series("F"))
    diff = np.sqrt(np.mean((p["F"][after] - F1) ** 2)) / case.press.max_force
    print(f"\npi_paper press: 3D force within {diff:.1e} of F_max RMS of the 1D model's")
    assert np.any(p["mode"] == "force") and diff < 0.05
    _, q = run(tmp_path / "pi", *overrides[:-1], "press.controller=pi")
    assert np.any(q["mode"] == "force") and np.all(np.isfinite(q["F"]))


@pytest.mark.parametrize("ranks", [1, 2])
def test_air_closed_in_by_the_paste_is_squeezed_by_boyles_law(tmp_path, ranks):
    """The full mold with a pocket of air inside the charge (4 columns by 2 layers of cells at
    mid-gap, 3.3 % of the volume; the vent shut by the paste), closing at 1 mm/s, the paste
    thin (eta = 360 Pa s) and frictionless so that the pressure is uniform: with compressible air
    (numerics.foam.air) the mold's volume loss is shared by the SMC's compaction and the
    pocket's isothermal compression, V = m/rho1(p) + V_a0 p_atm/(p_atm + p), and the sensors
    and the force follow the p of that balance plus the compaction's (4/3) eta |hdot|/h
    (within 2 % + 1 kPa from 10 ms on; 0.44 bar at the end). Incompressible air would leave
    all of it to the SMC: 1.18 bar. On 2 ranks the ranks' boundary (x = 100 mm) cuts the
    pocket in two: it is found closed in across them."""
    from scipy.optimize import brentq

    from foamsmc.foam.build import AIR, Mesh
    from foamsmc.foam.fields import read_internal_field
    from foamsmc.foam.run import prepare_case

    d = tmp_path / "pocket"
    overrides = [*PASTE, "material.viscosity.D1=720 Pa*s", "material.friction.lambda=0 Pa s/m",
                 "geometry.stack_length=200 mm",
                 "numerics.foam.vent_open_to_end=0", "numerics.foam.air=compressible",
                 "output.max_time=100 ms", f"numerics.foam.processors={ranks}"]
    case = load_case(CASE, overrides)
    build_case(case, d)
    prepare_case(d)
    centres, layers = Mesh.from_case(case).cells()
    pocket = (np.abs(centres[:, 0] - 0.1) < 0.01) & ((layers == 2) | (layers == 3))
    field = d / "0" / "alpha.smc"
    alpha = np.broadcast_to(read_internal_field(field), pocket.shape).copy()   # uniform 1
    alpha[pocket] = 0.0
    head, rest = field.read_text().split("internalField", 1)
    field.write_text(f"{head}internalField nonuniform List<scalar> {len(alpha)}\n(\n"
                     + "\n".join(f"{a:g}" for a in alpha) + f"\n);{rest.split(';', 1)[1]}")
    run_case(d, resume=True, progress=False)
    p = read_press_dat(d / "postProcessing" / "press.dat")

    g, eos = case.geometry, case.material.eos
    v = Mesh.from_case(case).volumes()
    air0 = v[pocket].sum() / v.sum()
    p_atm = AIR["p"]

    def balance(pressure, h):            # tool volume = SMC + air, per volume at contact
        smc = (1 - air0) * np.exp(brentq(lambda E: eos.pressure_of_strain(E) - pressure,
                                         -0.5, 0.0))
        return smc + air0 * p_atm / (p_atm + pressure) - h / g.stack_height

    late = p["t"] > 0.01
    eta = case.material.viscosity.D1 / 2
    exact = np.array([brentq(balance, 1.0, 5e6, args=(h,)) for h in p["h"][late]]) \
        + 4 / 3 * eta * np.abs(p["hdot"][late]) / p["h"][late]      # as 6.4, 109 Pa here
    # incompressible air: the SMC takes all of the volume the mold loses
    smc_alone = eos.pressure_of_strain(np.log((p["h"][late] / g.stack_height - air0)
                                              / (1 - air0)))
    sensors = np.array([p[f"p_{n}"][late] for n in g.sensors])
    force = p["F"][late] / (g.tool_length * g.tool_width)
    tolerance = 0.02 * exact + 1e3                 # 1 kPa: the flow into the pocket
    err_s = (np.abs(sensors - exact) / tolerance).max()
    err_F = (np.abs(force - exact) / tolerance).max()
    print(f"\nair pocket {air0 * 100:.2f} % of the volume: at the end p {exact[-1] / 1e5:.3f} bar "
          f"(Boyle + EOS), sensors {sensors[:, -1].min() / 1e5:.3f} .. "
          f"{sensors[:, -1].max() / 1e5:.3f}, F/(LW) {force[-1] / 1e5:.3f}; the SMC alone would "
          f"take {smc_alone[-1] / 1e5:.3f} bar; largest errors sensors {err_s:.2f}, force "
          f"{err_F:.2f} of 2 % + 1 kPa")
    assert smc_alone[-1] > 1.5 * exact[-1]                 # the test can tell the two apart
    assert err_s < 1 and err_F < 1
