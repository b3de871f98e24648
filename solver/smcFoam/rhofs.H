// Phase densities on the faces (included by VoF/alphaEqn.H and pEqn.H):
// the SMC's varies with its compaction, the compressible air's with p
const surfaceScalarField rho1f("rho1f", fvc::interpolate(rho1));
const surfaceScalarField rho2f("rho2f", fvc::interpolate(rho2));
