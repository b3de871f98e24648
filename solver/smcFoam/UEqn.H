    MRF.correctBoundaryVelocity(U);

    // Laminar mixture stress tau = mu (grad(U) + grad(U)^T), with the
    // registered mixture viscosity mu (the face value powerLawSlip uses)
    fvVectorMatrix UEqn
    (
        fvm::ddt(rho, U) + fvm::div(rhoPhi, U)
      + MRF.DDt(rho, U)
      - fvm::laplacian(mu, U)
     ==
        fvOptions(rho, U)
    );

    if (viscousTranspose)
    {
        UEqn -= fvc::div(mu*dev2(Foam::T(fvc::grad(U))));
    }

    UEqn.relax();

    fvOptions.constrain(UEqn);

    if (pimple.momentumPredictor())
    {
        solve
        (
            UEqn
         ==
            fvc::reconstruct
            (
                (
                    mixture.surfaceTensionForce()
                  - ghf*fvc::snGrad(rho)
                  - fvc::snGrad(p_rgh)
                ) * mesh.magSf()
            )
        );

        fvOptions.correct(U);
    }
