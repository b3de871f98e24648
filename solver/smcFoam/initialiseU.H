// Start from the potential flow of the mold motion instead of rest.
//
// A charge at rest (U = 0 in 0/U) that the mold starts to squeeze at hdot
// would see an impulsive start (an inertial pressure ~ rho u X/deltaT in the
// first step) and, for a creeping flow, a badly conditioned first
// pressure-velocity iteration, which can diverge on a fine gap mesh. The
// frictionless squeeze of a plug, u = -hdot x/h, w = hdot z/h, is itself a
// potential flow, so the potential flow of the mold motion (CorrectPhi of
// the boundary fluxes, as potentialFoam) is a close initial field.
// PIMPLE entry initialisePotentialFlow (default yes); only when U is zero
// and the vent is open somewhere (a charge that fills the mold compacts
// instead: its potential flow would leave through the closed vent).
// (the vent's cells: the face value at the vent is the air's, 0/alpha.smc)
const bool ventOpen =
    gMax(1 - alpha1.boundaryField()[ventPatchi].patchInternalField()()) > 0.5;
if
(
    initialisePotentialFlow
 && gMax(mag(U.primitiveField())()) == 0
 && ventOpen
)
{
    Info<< "Initialising U with the potential flow of the mold motion"
        << " (hdot = " << press.speed() << ")" << endl;

    moldSpeed.value() = press.speed();
    U.correctBoundaryConditions();

    phi = fvc::flux(U);
    #include "boundaryFlux.H"

    CorrectPhi
    (
        U,
        phi,
        p_rgh,
        dimensionedScalar("rAUf", dimTime/rho.dimensions(), 1),
        geometricZeroField(),
        pimple
    );

    U = fvc::reconstruct(phi);
    U.correctBoundaryConditions();

    Uf = fvc::interpolate(U);
    {
        const surfaceVectorField nf(mesh.Sf()/mesh.magSf());
        Uf += nf*(phi/mesh.magSf() - (nf & Uf));
    }

    mixture.correct();
    mu = mixture.mu();
}
