// Phase-fraction sources of the SMC's compaction (included by
// VoF/alphaEqn.H), as compressibleInterFoam: d alpha1/dt + div(alpha1 U) =
// alpha1 div(U) + dgdt, with dgdt = -alpha1 alpha2 D ln(rho1)/Dt (pEqn.H)
volScalarField::Internal Sp
(
    IOobject("Sp", runTime.timeName(), mesh),
    mesh,
    dimensionedScalar(dgdt.dimensions(), Zero)
);

volScalarField::Internal Su
(
    IOobject("Su", runTime.timeName(), mesh),
    mesh,
    dimensionedScalar(dgdt.dimensions(), Zero)
);

forAll(dgdt, celli)
{
    if (dgdt[celli] > 0.0)
    {
        Sp[celli] -= dgdt[celli]/max(1.0 - alpha1[celli], 1e-4);
        Su[celli] += dgdt[celli]/max(1.0 - alpha1[celli], 1e-4);
    }
    else if (dgdt[celli] < 0.0)
    {
        Sp[celli] += dgdt[celli]/max(alpha1[celli], 1e-4);
    }
}

volScalarField::Internal divU
(
    mesh.moving()
  ? fvc::div(phiCN() + mesh.phi())
  : fvc::div(phiCN())
);
