// Phase densities on the faces (included by VoF/alphaEqn.H and pEqn.H):
// the SMC's varies with its compaction
const surfaceScalarField rho1f("rho1f", fvc::interpolate(rho1));
const dimensionedScalar& rho2f(rho2);
