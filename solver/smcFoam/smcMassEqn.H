// The SMC's mass over the step, conservative (as rhoPimpleFoam's rhoEqn.H
// keeps rho to continuity beside the thermodynamic rho(p)):
//
//     (alpha1 rho1 V)^(n+1) = (alpha1 rho1 V)^n - dt sum_f alphaPhi rho1f,
//
// the step's phase-fraction flux times the face density. That mass is
// shared as alpha1 = min(m/rho1(p), 1) and rho1 = m/alpha1: rho1 keeps the
// EOS's value where the SMC has room (the flow front) and takes up, where a
// cell is full, the mismatch the pressure equation leaves between rho1(p)
// and continuity when its outer iterations stop (a relaxed pressure, the
// force tolerance), which would otherwise add up over the steps to a drift
// of the SMC's mass (docs/foam.md, Compaction). The next pressure equation
// starts from this rho1 (its old-time value) and sets rho1(p) again; sums
// over the cells telescope, so the mass changes by what leaves through the
// vent (pressForce.H) to round-off.
//
// A cell the phase fraction left full stays full: sharing its mass as
// alpha1 < 1 would put incompressible air inside the charge.
if (smcMassCorrection && !compaction.incompressible())
{
    // alpha1 of a full cell after the bounded (MULES) transport
    const scalar fullTolerance = 1e-6;

    const surfaceScalarField massPhi(alphaPhiStep*fvc::interpolate(rho1));

    scalarField m
    (
        alpha1.oldTime().primitiveField()*rho1.oldTime().primitiveField()
    );
    if (mesh.moving())
    {
        m *= mesh.V0().field()/mesh.V().field();
    }
    m -=
        runTime.deltaTValue()
       *fvc::surfaceIntegrate(massPhi)().primitiveField();

    scalarField& a = alpha1.primitiveFieldRef();
    scalarField& r = rho1.primitiveFieldRef();
    scalar dAlpha = 0, dRho = 0, lost = 0;
    label nKeptFull = 0;
    forAll(m, celli)
    {
        scalar a1 = min(max(m[celli]/r[celli], scalar(0)), scalar(1));

        // A full cell stays full (no air made inside a compacting charge):
        // where its mass is below rho1(p), the density takes the difference
        if (a[celli] >= 1 - fullTolerance && a1 < 1)
        {
            a1 = 1;
            ++nKeptFull;
        }
        dAlpha = max(dAlpha, mag(a1 - a[celli]));
        if (a1 > 1e-6)
        {
            dRho = max(dRho, mag(m[celli]/a1/r[celli] - 1));
            r[celli] = m[celli]/a1;
        }
        else
        {
            lost += (m[celli] - a1*r[celli])*mesh.V()[celli];
        }
        a[celli] = a1;
    }
    alpha1.correctBoundaryConditions();
    alpha2 = 1.0 - alpha1;
    rho = alpha1*rho1 + alpha2*rho2;

    // the heat capacity and conductivity of this phase fraction (the next
    // step's old-time rhoCp; a restart computes them from the written alpha)
    {
        const volScalarField limitedAlpha1(min(max(alpha1, scalar(0)), scalar(1)));
        rhoCp = limitedAlpha1*(rho1*Cp1 - rhoCp2) + rhoCp2;
        kappa = limitedAlpha1*(kappa1 - kappa2) + kappa2;
    }

    Info<< "SMC mass: alpha1 changed by at most " << returnReduce(dAlpha, maxOp<scalar>())
        << ", rho1 off rho1(p) by at most " << returnReduce(dRho, maxOp<scalar>())
        << ", " << press.widthScale()*returnReduce(lost, sumOp<scalar>())
        << " kg left in emptied cells, "
        << returnReduce(nKeptFull, sumOp<label>())
        << " full cells kept full" << endl;
}
