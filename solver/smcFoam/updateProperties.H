// Mixture properties after the phase fraction (and viscosity) update
{
    const volScalarField limitedAlpha1
    (
        "limitedAlpha1",
        min(max(alpha1, scalar(0)), scalar(1))
    );

    mu = mixture.mu();
    rhoCp = limitedAlpha1*(rhoCp1 - rhoCp2) + rhoCp2;
    kappa = limitedAlpha1*(kappa1 - kappa2) + kappa2;

    // Step-averaged SMC volume flux, recovered from the mass flux of the
    // alpha sub-cycles: rhoPhi = alphaPhi (rho1 - rho2) + phi rho2
    alphaPhiStep = (rhoPhi - phi*rho2)/(rho1 - rho2);
}
