// smcFoam's switches: PIMPLE entries of system/fvSolution, read here alone,
// at the start and every time step (as readDyMControls.H), with their
// defaults (docs/foam.md; the case keys of numerics.foam write them)
{
    const dictionary& d = pimple.dict();

    // CorrectPhi after the mold motion (squeezeMesh.H)
    correctPhi = d.lookupOrDefault("correctPhi", true);
    checkMeshCourantNo = d.lookupOrDefault("checkMeshCourantNo", false);

    // the explicit part div(mu dev2(T(grad(U)))) of the viscous stress
    viscousTranspose = d.lookupOrDefault("viscousTranspose", true);

    // boundary viscosity from the wall cell (wallViscosity.H) or the face
    wallViscosityFromCell =
        d.lookupOrDefault<word>("wallViscosity", "cell") == "cell";

    // the phase fraction in every outer iteration (interFoam) or the first
    alphaOuterCorrectors = d.lookupOrDefault("alphaOuterCorrectors", true);

    // the SMC's mass kept to its conservative balance (smcMassEqn.H)
    smcMassCorrection = d.lookupOrDefault("smcMassCorrection", true);

    // U's under-relaxation: gap, cell or openfoam, and its compaction
    // weighting (UEqn.H)
    relaxationForm = d.lookupOrDefault<word>("relaxation", "gap");
    if
    (
        relaxationForm != "gap" && relaxationForm != "cell"
     && relaxationForm != "openfoam"
    )
    {
        FatalIOErrorInFunction(d)
            << "relaxation " << relaxationForm
            << ": expected gap, cell or openfoam" << exit(FatalIOError);
    }
    compactionRelaxation = d.lookupOrDefault("compactionRelaxation", true);

    // SIMPLEC's coupling (pEqn.H): gap or all, and the bound of rAtU/rAU
    consistentCoupling = d.lookupOrDefault<word>("consistentCoupling", "gap");
    if (consistentCoupling != "gap" && consistentCoupling != "all")
    {
        FatalIOErrorInFunction(d)
            << "consistentCoupling " << consistentCoupling
            << ": expected gap or all" << exit(FatalIOError);
    }
    maxRAtURatio =
        d.lookupOrDefault<scalar>
        (
            "maxRAtURatio",
            consistentCoupling == "all" ? 10 : 1000
        );

    // the geometric relaxation of the viscosity (updateProperties.H; 1: none)
    viscosityRelaxation = d.lookupOrDefault<scalar>("viscosityRelaxation", 1);

    // U and p scaled to a new closing speed (moveMold.H, pressConstraint.H)
    scaleFlowWithSpeed = d.lookupOrDefault("scaleFlowWithSpeed", true);

    // a charge at rest starts from the potential flow (initialiseU.H)
    initialisePotentialFlow =
        d.lookupOrDefault("initialisePotentialFlow", true);

    // the largest speed of a converging outer iteration (divergenceCheck.H)
    maxVelocity = d.lookupOrDefault<scalar>("maxVelocity", 1e3);
}
