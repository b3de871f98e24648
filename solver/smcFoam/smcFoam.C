/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
-------------------------------------------------------------------------------
Application
    smcFoam

Description
    Compression molding of SMC (Meyer et al. 2022, model.md §4): two
    incompressible phases smc/air (VOF, interFoam's alpha equation), laminar,
    the SMC with the crossWLF viscosity, no gravity and no surface tension
    needed (g and sigma are read and may be 0), the energy equation
    rho Cp (dT/dt + U.grad(T)) = div(kappa grad(T)).

    The gap closes uniformly: every time step all mesh points are scaled in
    z about the bottom mold (z = 0), z_new = z_old h_new/h_old, at the
    closing speed the press controller (pressController, mirroring
    foamsmc/press.py) chose; the fluxes are made relative to the mesh motion
    as in interFoam (with correctPhi after the motion). The molds carry
    powerLawSlip (friction) and moldHeatFlux (gap conductance) conditions.

    Every time step: the press force on the top mold, the mold pressure at
    the sensors, the SMC mass in the domain and the SMC mass that left
    through the vent go to postProcessing/press.dat and the log.

    Case layout and dictionaries: docs/foam_case_contract.md.

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "CMULES.H"
#include "EulerDdtScheme.H"
#include "localEulerDdtScheme.H"
#include "CrankNicolsonDdtScheme.H"
#include "subCycle.H"
#include "immiscibleIncompressibleTwoPhaseMixture.H"
#include "pimpleControl.H"
#include "fvOptions.H"
#include "CorrectPhi.H"
#include "uniformDimensionedFields.H"
#include "OFstream.H"
#include "pressController.H"
#include "fiberOrientation.H"
#include "bundleCloud.H"
#include "compactionEOS.H"
#include "pressPimpleControl.H"
#include "moldForce.H"
#include "gapCoupling.H"
#include "mixedFvPatchFields.H"
#include "regionSplit.H"
#ifdef __GLIBC__
#include <malloc.h>
#endif

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    #ifdef __GLIBC__
    // Fields of the bundles' nodes (MB each) are made and dropped several
    // times a step; by default glibc gives such blocks back to the kernel
    // and faults them in again at the next use (docs/bundles.md, Cost).
    // Freed memory stays in the heap.
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    #endif

    argList::addNote
    (
        "Compression molding of Sheet Molding Compound: two-phase (smc/air)"
        " VOF flow in a closing mold with a virtual press, power-law mold"
        " friction and heat exchange with the mold."
    );

    #include "postProcess.H"

    #include "addCheckCaseOptions.H"
    #include "setRootCaseLists.H"
    #include "createTime.H"
    #include "createMesh.H"
    #include "initContinuityErrs.H"
    pressPimpleControl pimple(mesh);
    #include "createTimeControls.H"

    #include "createFields.H"
    #include "createOrientation.H"
    #include "createAlphaFluxes.H"
    #include "createPress.H"
    #include "createBundles.H"
    #include "initialiseU.H"

    #include "CourantNo.H"
    #include "setInitialDeltaT.H"

    // The step the solver would take without the press's cuts (a restart
    // continues with the uninterrupted run's: the written deltaT is the last,
    // cut step)
    scalar dtFree = runTime.deltaTValue();
    if (restart)
    {
        dtFree = pressState.lookupOrDefault<scalar>("dtFree", dtFree);
    }

    // * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        #include "readTimeControls.H"

        #include "readSmcControls.H"

        #include "CourantNo.H"
        #include "alphaCourantNo.H"
        #include "setDeltaT.H"

        // The flux divergence of the last step (the SMC's compaction) for
        // correctPhi after the mold motion; taken before the time index
        // moves on (fvMesh::phi() is zero after it until the mesh moves)
        const volScalarField divU0("divU0", fvc::div(fvc::absolute(phi, U)));

        ++runTime;

        Info<< "Time = " << runTime.timeName() << nl << endl;

        #include "moveMold.H"

        // --- Pressure-velocity PIMPLE corrector loop
        while (pimple.loop())
        {
            // alphaOuterCorrectors no: the phase fraction once per time step,
            // advected by the flux of the last step: cheaper, and for the
            // incompressible SMC the same force (docs/foam.md, Outer
            // iterations). Conservative all the same: that flux is
            // divergence free (correctPhi after the mold motion).
            if (pimple.firstIter() || alphaOuterCorrectors)
            {
                #include "alphaControls.H"
                #include "alphaEqnSubCycle.H"

                // Step-averaged SMC volume flux, recovered from the mass
                // flux of the alpha sub-cycles (the face densities of
                // alphaEqn.H): rhoPhi = alphaPhi (rho1f - rho2f) + phi rho2f
                {
                    #include "rhofs.H"
                    alphaPhiStep = (rhoPhi - phi*rho2f)/(rho1f - rho2f);
                }

                mixture.correct();
            }

            #include "updateProperties.H"

            if (pimple.frozenFlow())
            {
                continue;
            }

            #include "UEqn.H"

            // --- Pressure corrector loop
            while (pimple.correct())
            {
                #include "pEqn.H"
            }

            #include "TEqn.H"

            // force of this outer iteration (convergence test, see
            // pressPimpleControl)
            pimple.storeForce
            (
                moldForce
                (
                    p, mu, fvc::grad(U)(), sigmaF, topPatchi,
                    press.widthScale()
                )
            );
            Info<< "PIMPLE: force " << pimple.force() << " N, change "
                << pimple.forceChange() << ", estimated error "
                << pimple.forceError() << endl;

            #include "divergenceCheck.H"

            #include "pressConstraint.H"
        }

        #include "smcMassEqn.H"

        {
            // grad(U) at the end of the step: orientation, force, sensors
            const volTensorField gradU(fvc::grad(U));

            #include "AEqn.H"

            #include "pressForce.H"
        }

        #include "moveBundles.H"

        runTime.write();

        runTime.printExecutionTime(Info);
    }

    Info<< "End\n" << endl;

    return 0;
}


// ************************************************************************* //
