// Close the gap uniformly over this time step: all points scaled in z,
// z_new = z_old h_new/h_old (bottom mold at z = 0), the top mold moving at
// the press's closing speed hdot (< 0), which powerLawSlip reads as moldSpeed.
{
    const scalar hOld = h;
    const scalar hdotOld = hdot;
    hdot = press.speed();

    // A new closing speed (the controller's): the creeping flow and its
    // pressure scale with the speed, so the outer iterations start from the
    // last flow scaled rather than from one that no longer fits the molds.
    // (With the fiber stress the first iteration's force was then 100 times
    // off, and 60 iterations did not recover it.) PIMPLE entry
    // scaleFlowWithSpeed, default yes.
    if
    (
        hdotOld != 0 && hdot != hdotOld
     && pimple.dict().lookupOrDefault("scaleFlowWithSpeed", true)
    )
    {
        const scalar r = hdot/hdotOld;
        U.primitiveFieldRef() *= r;
        Uf *= r;
        p_rgh.primitiveFieldRef() *= r;
        p == p_rgh + rho*gh;
    }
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
