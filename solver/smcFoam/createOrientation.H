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
