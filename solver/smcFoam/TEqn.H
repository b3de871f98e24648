// Energy: rho Cp (dT/dt + U.grad(T)) = div(kappa grad(T)), no viscous
// heating; conservative form minus the continuity error of rho Cp
{
    rhoCpPhi = alphaPhiStep*(fvc::interpolate(rho1)*Cp1 - rhoCp2) + phi*rhoCp2;

    fvScalarMatrix TEqn
    (
        fvm::ddt(rhoCp, T) + fvm::div(rhoCpPhi, T)
      - fvm::Sp(fvc::ddt(rhoCp) + fvc::div(rhoCpPhi), T)
      - fvm::laplacian(kappa, T)
     ==
        fvOptions(rhoCp, T)
    );

    TEqn.relax();

    fvOptions.constrain(TEqn);

    TEqn.solve();

    fvOptions.correct(T);
}
