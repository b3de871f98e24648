// Fiber orientation, carried with the SMC: with the SMC's volume flux of the
// step (alphaPhiStep, the one MULES advected alpha with),
//
//     d(alpha A)/dt + div(alphaPhi A) = alpha DA/Dt,
//
// so that a cell the front has just reached holds the orientation of the
// SMC that came in, not the air's; the compaction source of the alpha
// equation carries A along. MULES's discrete alpha balance makes this
// keep a uniform A uniform on the moving mesh. A small floor alphaSmall
// (times (A - A_old)/dt) keeps A in the air cells where it was. The rate
// (fiberOrientation::rate, from gradU of smcFoam.C) is explicit at the start
// of the step; then A is
// projected onto physical tensors (trace 1, PSD).
{
    const dimensionedScalar alphaSmallByDt
    (
        orientation.alphaSmall()/runTime.deltaT()
    );

    // the SMC's own volume change (compaction) carries A unchanged: minus
    // the discrete source of the alpha equation times A
    const volScalarField::Internal alphaSource
    (
        fvc::ddt(alpha1)().internalField() + fvc::div(alphaPhiStep)().internalField()
    );

    fvSymmTensorMatrix AEqn
    (
        fvm::ddt(alpha1, A) + fvm::div(alphaPhiStep, A)
      - fvm::Sp(alphaSource, A)
      + fvm::Sp(alphaSmallByDt, A)
     ==
        alpha1()*orientation.rate(A.oldTime(), gradU)
      + alphaSmallByDt*A.oldTime()()
    );

    AEqn.solve();

    orientation.project(A);
}
