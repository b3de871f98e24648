{
    rAU.ref() = 1.0/UEqn.A();

    // SIMPLEC ("consistent yes" in PIMPLE): the pressure equation with
    // rAtU = 1/(A - H1) instead of 1/A. The SMC is a creeping flow,
    // mu deltaT/(rho delta^2) ~ 1e5, in a thin gap: there the velocity
    // responds to pressure mostly by plug modes (uniform through the gap),
    // which the strong viscous coupling across the gap does not resist, and
    // 1/A underestimates that response by about (delta_x/delta_z)^2. The
    // full SIMPLEC (consistentCoupling all, as pimpleFoam) overestimates it
    // (rAtU ~ deltaT/rho): the outer iterations then converge slowly or
    // diverge unless rAtU is capped by a mesh-dependent ratio.
    // consistentCoupling gap (default) removes from A only the coupling
    // across the faces normal to the gap (weight (n.e_z)^2 per face), so
    // rAtU ~ 1/(A without the across-gap viscous terms): the right response
    // of the plug modes on any cell aspect ratio, and rAtU ~ rAU in the air.
    // rAtU is bounded by maxRAtURatio rAU (default 1000; pimpleFoam: 10).
    tmp<volScalarField> rAtU(rAU());

    if (pimple.consistent())
    {
        tmp<volScalarField> tH1;
        if (consistentCoupling == "all")
        {
            tH1 = UEqn.H1();
        }
        else
        {
            tH1 = volScalarField::New
            (
                "H1gap",
                mesh,
                dimensionedScalar(UEqn.A()().dimensions(), Zero),
                extrapolatedCalculatedFvPatchScalarField::typeName
            );
            scalarField& H1 = tH1.ref().primitiveFieldRef();
            H1 = gapCoupling(UEqn);
            if (bundleCoupling.size())
            {
                H1 += bundleCoupling;
            }
            H1 /= mesh.V().field();
            tH1.ref().correctBoundaryConditions();
        }

        rAtU = 1.0/max(1.0/rAU() - tH1, 1.0/(maxRAtURatio*rAU()));
    }

    surfaceScalarField rAUf("rAUf", fvc::interpolate(rAU()));
    surfaceScalarField rAtUf("rAtUf", fvc::interpolate(rAtU()));

    volVectorField HbyA(constrainHbyA(rAU()*UEqn.H(), U, p_rgh));
    surfaceScalarField phiHbyA
    (
        "phiHbyA",
        fvc::flux(HbyA)
      + MRF.zeroFilter(fvc::interpolate(rho*rAU())*fvc::ddtCorr(U, Uf))
    );
    MRF.makeRelative(phiHbyA);

    if (pimple.consistent())
    {
        // As pimpleFoam, but with the cell gradient reconstructed from the
        // face gradient (not fvc::grad): U = HbyA - rAU reconstruct(snGrad p)
        // at convergence then, the fixed point of PISO, whatever rAtU/rAU.
        // (fvc::grad differs from it where p jumps, at the flow front, and
        // the difference, multiplied by rAtU - rAU, shifts the solution.)
        const surfaceScalarField snGradpMagSf
        (
            fvc::snGrad(p_rgh)*mesh.magSf()
        );
        phiHbyA += (rAtUf - rAUf)*snGradpMagSf;
        HbyA -= (rAU() - rAtU())*fvc::reconstruct(snGradpMagSf);
    }

    if (p_rgh.needReference())
    {
        fvc::makeRelative(phiHbyA, U);
        adjustPhi(phiHbyA, U, p_rgh);
        fvc::makeAbsolute(phiHbyA, U);
    }

    surfaceScalarField phig
    (
        (
            mixture.surfaceTensionForce()
          - ghf*fvc::snGrad(rho)
        )*rAtUf*mesh.magSf()
    );

    phiHbyA += phig;

    // Update the pressure BCs to ensure flux consistency
    constrainPressure(p_rgh, U, phiHbyA, rAtUf, MRF);

    // Compressibility of the SMC (compressibleInterFoam's p_rghEqnComp1):
    // (alpha1/rho1) D rho1/Dt with rho1 = rho1(p) of the compaction EOS,
    // linearised in p_rgh; and of the compressible air where the paste has
    // closed it in (p_rghEqnComp2, rho2 = rho20 (p + pAir)/pAir)
    tmp<fvScalarMatrix> p_rghEqnComp1;
    tmp<fvScalarMatrix> p_rghEqnComp2;
    {
        #include "rhofs.H"
        p_rghEqnComp1 =
            pos(alpha1)
           *(
                (
                    fvc::ddt(alpha1, rho1) + fvc::div(alphaPhiStep*rho1f)
                )/rho1
              - fvc::ddt(alpha1) - fvc::div(alphaPhiStep)
              + (alpha1*psi1/rho1)*correction(fvm::ddt(p_rgh))
            );
        if (airCompressible)
        {
            #include "airClosedIn.H"
            const surfaceScalarField alphaPhi2("alphaPhi2", phi - alphaPhiStep);
            p_rghEqnComp2 =
                airClosedIn*pos(alpha2)
               *(
                    (
                        fvc::ddt(alpha2, rho2) + fvc::div(alphaPhi2*rho2f)
                    )/rho2
                  - fvc::ddt(alpha2) - fvc::div(alphaPhi2)
                  + (alpha2*psi2/rho2)*correction(fvm::ddt(p_rgh))
                );
        }
    }

    while (pimple.correctNonOrthogonal())
    {
        fvScalarMatrix p_rghEqnIncomp
        (
            fvc::div(phiHbyA) - fvm::laplacian(rAtUf, p_rgh)
        );

        fvScalarMatrix p_rghEqn(p_rghEqnComp1() + p_rghEqnIncomp);
        if (p_rghEqnComp2.valid())
        {
            p_rghEqn += p_rghEqnComp2();
        }

        p_rghEqn.setReference(pRefCell, getRefCellValue(p_rgh, pRefCell));

        p_rghEqn.solve(mesh.solver(p_rgh.select(pimple.finalInnerIter())));

        if (pimple.finalNonOrthogonalIter())
        {
            dgdt = -alpha2*(p_rghEqnComp1() & p_rgh);
            if (p_rghEqnComp2.valid())
            {
                dgdt += alpha1*(p_rghEqnComp2() & p_rgh);
            }

            phi = phiHbyA + p_rghEqnIncomp.flux();

            p_rgh.relax();

            U = HbyA
              + rAtU()*fvc::reconstruct((phig + p_rghEqnIncomp.flux())/rAtUf);
            U.correctBoundaryConditions();
            fvOptions.correct(U);
        }
    }

    #include "continuityErrs.H"

    // Correct Uf for the moving mesh (fvc::correctUf without the
    // mesh.dynamic() test: the mesh is a plain fvMesh moved by moveMold.H)
    {
        Uf = fvc::interpolate(U);
        const surfaceVectorField nf(mesh.Sf()/mesh.magSf());
        Uf += nf*(phi/mesh.magSf() - (nf & Uf));
    }

    // Make the fluxes relative to the mesh motion
    fvc::makeRelative(phi, U);

    p == p_rgh + rho*gh;

    // The SMC's density at its pressure: the EOS pressure is p less the
    // isotropic fiber stress the pressure carries (UEqn.H),
    // p_EOS = p - eta2 (A:D)/3 in the SMC
    {
        volScalarField pEOS("pEOS", p);
        if (orientation.fiberStress())
        {
            const volScalarField smc(min(max(alpha1, scalar(0)), scalar(1)));
            pEOS -=
                smc*orientation.eta2Ratio()*muSmc
               *(A && symm(fvc::grad(U)))/3;
        }
        compaction.correct(pEOS, rho1, psi1);
        if (airCompressible)
        {
            #include "airDensity.H"
        }
        rho = alpha1*rho1 + alpha2*rho2;
    }

    if (p_rgh.needReference())
    {
        p += dimensionedScalar
        (
            "p",
            p.dimensions(),
            pRefValue - getRefCellValue(p, pRefCell)
        );
        p_rgh = p - rho*gh;
    }
}
