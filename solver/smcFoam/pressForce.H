// Press force, mold pressures and SMC masses at the end of the time step;
// the controller decides the closing speed of the next step.
//
// F = widthScale sum_topMold ((p I - tau - sigmaF).Sf).e_z, tau = 2 mu
// dev(symm(grad(U))), sigmaF the fiber stress: the push of the charge on the top
// mold, > 0 in compression.
// Mold pressure at a sensor = -sigma_zz = p - tau_zz - sigmaF_zz on the
// bottom mold, 0 on faces with alpha_f < 0.5. X: the flow front's tip.
// gradU: smcFoam.C, at the end of the step.
{
    const scalar F =
        moldForce(p, mu, gradU, sigmaF, topPatchi, press.widthScale());

    scalarList sensorP(sensorFaces.size(), Zero);
    {
        const scalarField& pb = p.boundaryField()[bottomPatchi];
        const scalarField& mub = mu.boundaryField()[bottomPatchi];
        const tensorField& gradUb = gradU.boundaryField()[bottomPatchi];
        const symmTensorField& sigmaFb = sigmaF.boundaryField()[bottomPatchi];
        const scalarField& alphab = alpha1.boundaryField()[bottomPatchi];

        forAll(sensorFaces, s)
        {
            scalar sum = 0;
            label n = 0;
            for (const label facei : sensorFaces[s])
            {
                if (alphab[facei] >= 0.5)
                {
                    sum +=
                        pb[facei]
                      - 2*mub[facei]*dev(symm(gradUb[facei])).zz()
                      - sigmaFb[facei].zz();
                }
                ++n;
            }
            reduce(sum, sumOp<scalar>());
            reduce(n, sumOp<label>());
            sensorP[s] = n > 0 ? sum/n : 0;
        }
    }

    const scalarField smcV(alpha1.primitiveField()*mesh.V().field());
    const scalar smcMass =
        press.widthScale()*gSum(smcV*rho1.primitiveField());

    // Orientation of the whole charge: SMC-volume average of A
    const symmTensor Aavg =
        gSum(smcV*A.primitiveField())/max(gSum(smcV), VSMALL);

    smcOut +=
        press.widthScale()
       *gSum
        (
            alphaPhiStep.boundaryField()[ventPatchi]
           *rho1.boundaryField()[ventPatchi]
        )
       *runTime.deltaTValue();

    // The vent is shut where the paste reaches it (libsmc's vent condition,
    // its fixed-value fraction on U). A compressible SMC then carries the
    // force through the hold; an incompressible one cannot be squeezed
    // further (the pressure equation loses its last fixed value): the run
    // ends once less than ventOpenToEnd of the vent is open (0: never).
    scalar ventOpen = 1;
    {
        const fvPatchVectorField& Uvent = U.boundaryField()[ventPatchi];
        const scalarField& magSfVent = mesh.magSf().boundaryField()[ventPatchi];
        const scalar ventArea = gSum(magSfVent);
        if (isA<mixedFvPatchVectorField>(Uvent) && ventArea > 0)
        {
            const scalarField& shut =
                refCast<const mixedFvPatchVectorField>(Uvent).valueFraction();
            ventOpen = gSum((1 - shut)*magSfVent)/ventArea;
            if (ventOpen < 1)
            {
                Info<< "Press: vent " << 100*ventOpen << " % open" << endl;
            }
        }
    }
    const bool full = ventOpen < press.ventOpenToEnd();

    // Flow front: the farthest point of a cell the SMC fills to half or more
    // (the tip of the fountain flow; the tool is filled when it reaches the
    // tool's end); the tool's end once a run without hold ends full
    scalar X = mesh.bounds().max().x();
    if (!full)
    {
        X = 0;
        const labelListList& cellPoints = mesh.cellPoints();
        const pointField& points = mesh.points();
        forAll(alpha1, celli)
        {
            if (alpha1[celli] >= 0.5)
            {
                for (const label pointi : cellPoints[celli])
                {
                    X = max(X, points[pointi].x());
                }
            }
        }
        reduce(X, maxOp<scalar>());
    }
    filled = filled || X >= mesh.bounds().max().x()*(1 - 1e-9);

    const word mode = press.mode();

    Info<< "Press: t = " << runTime.value()
        << ", h = " << h
        << ", hdot = " << hdot
        << ", F = " << F
        << ", mode = " << mode
        << ", smcMass = " << smcMass
        << ", smcVolume = " << press.widthScale()*gSum(smcV)
        << ", smcOut = " << smcOut << endl;

    if (pressFilePtr.valid())
    {
        OFstream& os = pressFilePtr();
        os  << runTime.value() << ' ' << h << ' ' << hdot << ' ' << F
            << ' ' << mode << ' ' << smcMass << ' ' << smcOut
            << ' ' << Aavg.xx() << ' ' << Aavg.yy() << ' ' << Aavg.xy()
            << ' ' << X;
        for (const scalar ps : sensorP)
        {
            os  << ' ' << ps;
        }
        os  << endl;
    }

    press.update(runTime.value(), runTime.deltaTValue(), h, F);

    // written with the fields at write times (also by writeAndEnd below)
    press.store(pressState);
    pressState.set("smcOut", smcOut);
    pressState.set("moldSpeed", hdot);
    pressState.set("filled", filled);
    pressState.set("dtFree", dtFree);

    if (press.constrained())
    {
        Info<< "Press: the next step starts at hdot = " << press.speed()
            << endl;
    }
    else if (press.switched() && press.speed() != hdot)
    {
        Info<< "Press: next control period hdot = " << press.speed()
            << " (dF/dhdot " << press.sensitivity()
            << ", dF/dt " << press.drift() << ")" << endl;
    }

    if (press.finished(runTime.value()))
    {
        Info<< "Press: end, " << runTime.value() - press.switchTime()
            << " s after the switch" << endl;
        runTime.writeAndEnd();
    }
    else if (full)
    {
        Info<< "Press: the tool is full at t = " << runTime.value()
            << " s (vent " << 100*ventOpen << " % open): end" << endl;
        runTime.writeAndEnd();
    }
}
