// Fiber orientation tensor A (0/A, dimensionless) and its model
// (constant/orientationProperties: closure, xi, CI, eta2/eta)

Info<< "Reading field A\n" << endl;
volSymmTensorField A
(
    IOobject
    (
        "A",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

fiberOrientation orientation(mesh);
orientation.project(A);

// Fiber stress of the SMC without its isotropic part, eta2 A4:D times the
// SMC fraction (fiberOrientation::anisotropicStress, UEqn.H: the pressure carries the
// isotropic part), updated in every outer iteration; the press force and the
// sensor pressures include it
volSymmTensorField sigmaF
(
    IOobject
    (
        "fiberStress",
        runTime.timeName(),
        mesh,
        // a restart reads it: the mold friction's wall traction (powerLawSlip)
        // of the first iteration is the last one's of the uninterrupted run
        orientation.fiberStress() ? IOobject::READ_IF_PRESENT : IOobject::NO_READ,
        orientation.fiberStress() ? IOobject::AUTO_WRITE : IOobject::NO_WRITE
    ),
    mesh,
    dimensionedSymmTensor(dimPressure, Zero)
);
