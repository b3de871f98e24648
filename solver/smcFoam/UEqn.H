    MRF.correctBoundaryVelocity(U);

    // Laminar mixture stress tau = mu (grad(U) + grad(U)^T), with the
    // registered mixture viscosity mu (the face value powerLawSlip uses)
    fvVectorMatrix UEqn
    (
        fvm::ddt(rho, U) + fvm::div(rhoPhi, U)
      + MRF.DDt(rho, U)
      - fvm::laplacian(mu, U)
     ==
        fvOptions(rho, U)
    );

    // grad(U) of this iteration, once for both explicit stresses
    tmp<volTensorField> tgradU;
    const bool twoWayBundles = bundles.valid() && bundles->twoWay();
    if (viscousTranspose || orientation.fiberStress() || twoWayBundles)
    {
        tgradU = fvc::grad(U);
    }

    if (viscousTranspose)
    {
        UEqn -= fvc::div(mu*dev2(Foam::T(tgradU())));
    }

    // The compacting SMC relaxes U on the paste's part of the matrix alone
    // (its diagonal and across-gap coupling before the fiber and bundle
    // terms; taken only when such terms follow, else it is the whole). The
    // implicit half of the fiber stress's both-sides diffusion, ~1e3 times
    // the paste's coefficients, already damps every outer iteration; relaxed
    // on top of it, the plug modes move so little per iteration that the
    // force test stops far from convergence (docs/foam.md, Fiber orientation
    // and fiber stress). The incompressible SMC relaxes the whole diagonal:
    // with the fiber part unrelaxed its iterations diverge.
    const bool pasteOnly =
        !compaction.incompressible()
     && (orientation.fiberStress() || twoWayBundles);
    const scalarField Dpaste(pasteOnly ? UEqn.diag() : scalarField());
    const scalarField gapPaste
    (
        pasteOnly ? gapCoupling(UEqn)() : scalarField()
    );

    // Fiber stress, explicit (it is ~2500 times the paste's viscous stress).
    // Its isotropic part -eta2 (A:D)/3 I is left to the pressure: the SMC is
    // incompressible, so p here is p + eta2 (A:D)/3 of model.md §1.4 and
    // the stress on the molds, -p I + tau + eta2 A4:D, is the same. (In the
    // momentum equation that part would lag by one outer iteration and act
    // like an explicit pressure gradient far above the viscous stress: the
    // iterations diverge.)
    // Stabilised by both-sides diffusion with the tensor diffusivity
    // etaS = stabilisation eta2 (A + stabilisationIsotropic I): the implicit
    // and explicit laplacians cancel once the outer iterations converge.
    // eta2 A stiffens each direction about as the fibers do (A_xx against
    // A_xxxx for the momentum along x); a scalar etaS converges only as
    // 1 - eta/eta2 per iteration, and eta2 A alone, with nothing across the
    // fibers, diverges (docs/foam.md, Fiber orientation and fiber stress).
    if (orientation.fiberStress())
    {
        const volScalarField smc(min(max(alpha1, scalar(0)), scalar(1)));
        sigmaF = smc*orientation.anisotropicStress(A, tgradU(), muSmc);

        const volSymmTensorField etaS
        (
            "etaS",
            orientation.stabilisation()*orientation.eta2Ratio()*smc*muSmc
           *(A + orientation.stabilisationIsotropic()*symmTensor::I)
        );
        UEqn +=
          - fvc::div(sigmaF)
          - fvm::laplacian(etaS, U)
          + fvc::laplacian(etaS, U);
    }

    // The bundles' drag on the matrix (two-way coupling). Their
    // stabilisation along the gap (both-sides diffusion, zero when
    // converged) couples a cell with its neighbours as strongly as it adds
    // to the diagonal, for every velocity component: pEqn.H's SIMPLEC counts
    // it with the coupling across the gap. Else the pressure sees the cells
    // as far stiffer than they are and over-corrects a vertical mode (U_z
    // across the gap, p linear in z) that only the paste resists: the outer
    // iterations diverge by it.
    scalarField bundleCoupling;
    if (twoWayBundles)
    {
        const tmp<fvVectorMatrix> tReaction(bundles->reaction(U, tgradU()));
        bundleCoupling = -alongGapCoupling(tReaction());
        UEqn -= tReaction;
    }

    // Under-relaxation of U, smcFoam's own (PIMPLE entry relaxation, default
    // gap; openfoam = fvMatrix::relax, cell = the whole cell diagonal).
    // fvMatrix::relax adds, at every boundary face, the largest component of
    // the face's implicit coefficient to the diagonal of all components (and
    // the same times the current U to the source): at the molds' slip faces
    // the wall-normal coefficient ~eta/(delta/2) then pins the tangential
    // velocity of the wall cells to its last value, even at factor 1. Across
    // the thin gap that freezes the plug modes, which carry the flow front and
    // the compaction. gap: the cell diagonal without the across-gap
    // coefficients (which do not resist the plug modes), times 1/f - 1, with
    // the fvSolution factor only where the SMC is stiff over a step:
    // f = 1 - (1 - factor) s, s = (1 - alpha) + alpha beta/(1 + beta),
    // beta = K dt/eta, K = rho1/psi1 (PIMPLE entry compactionRelaxation, yes).
    {
        const word name(U.select(pimple.finalInnerIter()));
        if (relaxationForm == "openfoam")
        {
            UEqn.relax();
        }
        else if (mesh.relaxEquation(name))
        {
            const scalar factor = mesh.equationRelaxationFactor(name);
            scalarField& D = UEqn.diag();
            scalarField Drelax(pasteOnly ? Dpaste : D);
            if (relaxationForm == "gap")
            {
                Drelax -= pasteOnly ? gapPaste : gapCoupling(UEqn)();
                Drelax = max(Drelax, 0.0);
            }

            scalarField f(D.size(), factor);
            if (compactionRelaxation)
            {
                const scalar dt = runTime.deltaTValue();
                forAll(f, celli)
                {
                    const scalar a =
                        min(max(alpha1[celli], scalar(0)), scalar(1));
                    const scalar K = rho1[celli]/max(psi1[celli], 1e-30);
                    const scalar beta = K*dt/mu[celli];
                    f[celli] = 1 - (1 - factor)*((1 - a) + a*beta/(1 + beta));
                }
            }
            const scalarField extra((1/f - 1)*Drelax);
            D += extra;
            UEqn.source() += extra*U.primitiveField();
        }
    }

    fvOptions.constrain(UEqn);

    if (pimple.momentumPredictor())
    {
        solve
        (
            UEqn
         ==
            fvc::reconstruct
            (
                (
                    mixture.surfaceTensionForce()
                  - ghf*fvc::snGrad(rho)
                  - fvc::snGrad(p_rgh)
                ) * mesh.magSf()
            )
        );

        fvOptions.correct(U);
    }
