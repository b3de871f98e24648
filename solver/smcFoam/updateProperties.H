// Mixture properties after the phase fraction (and viscosity) update
{
    const volScalarField limitedAlpha1
    (
        "limitedAlpha1",
        min(max(alpha1, scalar(0)), scalar(1))
    );

    // The viscosity at this iteration's strain rate, relaxed geometrically
    // from the last iteration's (PIMPLE viscosityRelaxation,
    // numerics.foam.viscosity_relaxation, default 1: none;
    // not in a step's first iteration). The shear-thinning paste (n = 0.385)
    // makes the outer iterations a Picard iteration on eta(gamma_dot), which
    // without it ends in a limit cycle (docs/foam.md, Outer iterations).
    const scalar muRelax =
        pimple.firstIter()
      ? 1
      : viscosityRelaxation;
    auto update = [muRelax](volScalarField& f, const tmp<volScalarField>& fNew)
    {
        if (muRelax < 1)
        {
            f = f*pow(fNew/f, muRelax);
        }
        else
        {
            f = fNew;
        }
    };
    update(mu, mixture.mu());
    update(muSmc, rho10*mixture.nuModel1().nu());

    #include "wallViscosity.H"

    rhoCp = limitedAlpha1*(rho1*Cp1 - rhoCp2) + rhoCp2;
    kappa = limitedAlpha1*(kappa1 - kappa2) + kappa2;

}
