// Mixture properties after the phase fraction (and viscosity) update
{
    const volScalarField limitedAlpha1
    (
        "limitedAlpha1",
        min(max(alpha1, scalar(0)), scalar(1))
    );

    mu = mixture.mu();

    // Viscosity on the boundary faces: by default that of the wall cell
    // (wallViscosity cell), not the one of the face temperature. With a hot
    // mold the face temperature (moldHeatFlux: up to 50 K above the first
    // cell) gives a face viscosity ~30x below the cell's, a skin thinner
    // than the cell, and the outer iterations diverged on it. The same mu
    // enters fvm::laplacian(mu, U), powerLawSlip (eta/delta) and the press
    // force. wallViscosity face keeps the face values.
    if (wallViscosityFromCell)
    {
        volScalarField::Boundary& mubf = mu.boundaryFieldRef();
        forAll(mubf, patchi)
        {
            if (!mubf[patchi].coupled())
            {
                mubf[patchi] == mubf[patchi].patchInternalField();
            }
        }
    }
    rhoCp = limitedAlpha1*(rhoCp1 - rhoCp2) + rhoCp2;
    kappa = limitedAlpha1*(kappa1 - kappa2) + kappa2;

    // Step-averaged SMC volume flux, recovered from the mass flux of the
    // alpha sub-cycles: rhoPhi = alphaPhi (rho1 - rho2) + phi rho2
    alphaPhiStep = (rhoPhi - phi*rho2)/(rho1 - rho2);
}
