// The compressible air's density at the gauge pressure p: an isothermal ideal
// gas, rho2 = rho20 (p + pAir)/pAir, floored at a thousandth of rho20 (a cell
// that the outer iterations put below vacuum)
rho2 = max(rho20*(p + pAir)/pAir, 1e-3*rho20);
