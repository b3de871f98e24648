// Close the gap uniformly over this time step: all points scaled in z,
// z_new = z_old h_new/h_old (bottom mold at z = 0), the top mold moving at
// the press's closing speed hdot (< 0), which powerLawSlip reads as moldSpeed.
{
    const scalar hOld = h;
    hdot = press.speed();
    h = hOld + hdot*runTime.deltaTValue();

    if (h <= 1e-3*hOld)
    {
        FatalErrorInFunction
            << "The gap closes: h = " << hOld << " -> " << h
            << " over deltaT = " << runTime.deltaTValue()
            << " at hdot = " << hdot
            << exit(FatalError);
    }

    moldSpeed.value() = hdot;

    pointField newPoints(mesh.points());
    newPoints.replace(vector::Z, newPoints.component(vector::Z)*(h/hOld));
    mesh.movePoints(newPoints);

    gh = (g & mesh.C()) - ghRef;
    ghf = (g & mesh.Cf()) - ghRef;

    MRF.update();

    if (correctPhi)
    {
        // Absolute flux from the mapped surface velocity, with the new
        // mold velocity on the boundary (the powerLawSlip walls are not
        // fixesValue(), so CorrectPhi would not set their flux itself)
        phi = mesh.Sf() & Uf;

        U.correctBoundaryConditions();
        #include "boundaryFlux.H"

        #include "correctPhi.H"

        // Make the flux relative to the mesh motion
        fvc::makeRelative(phi, U);

        mixture.correct();
    }

    if (checkMeshCourantNo)
    {
        #include "meshCourantNo.H"
    }
}
