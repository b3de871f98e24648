// Close the gap uniformly from hStart, the gap at the start of the step, at
// closing speed hdot (< 0) over the step: all points scaled in z about the
// bottom mold (z = 0), z_new = z h_new/h, the top mold moving at hdot, which
// powerLawSlip reads as moldSpeed. Moved again within a step (a new trial
// speed of the force constraint), the motion and its fluxes still run from
// the step's old points (polyMesh keeps them for the time step).
{
    const scalar hNew = hStart + hdot*runTime.deltaTValue();

    if (hNew <= 1e-3*hStart)
    {
        FatalErrorInFunction
            << "The gap closes: h = " << hStart << " -> " << hNew
            << " over deltaT = " << runTime.deltaTValue()
            << " at hdot = " << hdot
            << exit(FatalError);
    }

    moldSpeed.value() = hdot;

    pointField newPoints(mesh.points());
    newPoints.replace(vector::Z, newPoints.component(vector::Z)*(hNew/h));
    h = hNew;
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
