"""Human-readable summaries of validated configuration objects."""

from __future__ import annotations

from foamsmc import units
from foamsmc.config.material import Material


def describe_material(m: Material) -> str:
    """The card's values in engineers' units, SI, and derived quantities."""
    v, f, fr, th = m.viscosity, m.fibers, m.friction, m.thermal
    eos = m.eos
    rows = [
        ("density", m.density, "kg/m^3"),
        ("viscosity.D1", v.D1, "kPa s"),
        ("viscosity.shear_rate_0", v.shear_rate_0, "1/s"),
        ("viscosity.n", v.n, ""),
        ("viscosity.T_star", v.T_star, "degC"),
        ("viscosity.alpha1", v.alpha1, ""),
        ("viscosity.alpha2", v.alpha2, "K"),
        ("friction.lambda", fr.lambda_, "MN s/m^3"),
        ("friction.m", fr.m, ""),
        ("friction.v0", fr.v0, "mm/s"),
        ("thermal.specific_heat", th.specific_heat, "J/(kg K)"),
        ("thermal.conductivity", th.conductivity, "W/(m K)"),
        ("thermal.gap_conductance", th.gap_conductance, "W/(m^2 K)"),
        ("fibers.volume_fraction", f.volume_fraction, ""),
        ("fibers.length", f.length, "mm"),
        ("fibers.bundle_area", f.bundle_area, "mm^2"),
        ("fibers.youngs_modulus", f.youngs_modulus, "GPa"),
    ]
    out = [f"material card {m.name}" + (f"  ({m.source})" if m.source else ""), ""]
    out += [f"  {'key':<28}{'value':>14}  {'unit':<10}{'SI value':>14}"]
    for key, si, unit in rows:
        shown = units.to(si, unit) if unit else si
        out.append(f"  {key:<28}{shown:>14.6g}  {unit:<10}{si:>14.6g}")
    out += [
        "",
        "  derived",
        f"    bundle radius R = sqrt(A/pi)        {units.to(f.radius, 'mm'):.4f} mm",
        f"    aspect ratio r_p                    {f.r_p:.1f}",
        f"    eta2/eta (Shaqfeh-Fredrickson)      {f.eta2_ratio:.0f}",
        f"    closure                             {f.closure}, xi = {f.shape_factor:g}, "
        f"C_I = {f.interaction:g}",
        f"    eta at 1 1/s, 24 degC / 145 degC    {units.to(v(1.0, 297.15), 'kPa s'):.4g} / "
        f"{units.to(v(1.0, 418.15), 'kPa s'):.4g} kPa s",
        f"    EOS table '{m.compaction.table}' ({m.compaction.interpolation}), "
        f"{eos.strain.size} points up to {units.to(eos.table_pressure[-1], 'bar'):.4g} bar "
        f"at E = {eos.strain[-1]:.4f}",
    ]
    return "\n".join(out)
