/*---------------------------------------------------------------------------*\
  foamsmc: compression molding of SMC
-------------------------------------------------------------------------------
Application
    smcBundleFlow

Description
    Moves the fiber bundles of a case (libsmc bundleCloud, constant/
    bundleProperties and bundles.csv) through the frozen velocity field U of
    the start time, from startTime to endTime in steps of deltaT, writing
    <time>/bundles.csv and VTK/bundles_<time>.vtk at the write times. The
    mesh does not move. For verifying the bundle kinematics against exact
    solutions (simple shear, planar elongation: model.md §5 and 6.1)
    and for timing the bundle work alone.

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "bundleCloud.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Move the fiber bundles through the frozen velocity field U"
    );

    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"

    const volVectorField U
    (
        IOobject("U", runTime.timeName(), mesh, IOobject::MUST_READ),
        mesh
    );

    // The SMC everywhere unless the case has a phase fraction
    const volScalarField alpha
    (
        IOobject("alpha.smc", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT),
        mesh,
        dimensionedScalar("one", dimless, 1)
    );

    const volScalarField mu
    (
        IOobject("mu", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT),
        mesh,
        dimensionedScalar("mu", dimDynamicViscosity, 1)
    );

    bundleCloud bundles(mesh);

    Info<< "\nStarting time loop\n" << endl;
    while (runTime.loop())
    {
        bundles.move(U, alpha, mu, runTime.deltaTValue());
        Info<< "Time = " << runTime.timeName()
            << "  bundle length error " << bundles.lengthError()
            << "  drag " << bundles.totalDrag()
            << "  bundle seconds " << bundles.cpuTime()
            << "  lists reused " << bundles.reuseFraction()
            << "  split (sample project contact couple) ("
            << bundles.split()[0] << ' ' << bundles.split()[1] << ' '
            << bundles.split()[2] << ' ' << bundles.split()[3] << ')'
            << "  contacts " << bundles.contacts()
            << "  tolerated " << bundles.toleratedContacts()
            << "  deep " << bundles.deepContacts()
            << "  overlap " << bundles.maxOverlap()
            << "  contact force " << bundles.contactForce()
            << "  lubrication force " << bundles.lubricationForce()
            << "  pairs " << bundles.contactPairs()
            << "  sweeps " << bundles.sweeps()
            << "  contact split (find lubricate sweeps finish) ("
            << bundles.contactSplit()[0] << ' ' << bundles.contactSplit()[1]
            << ' ' << bundles.contactSplit()[2] << ' '
            << bundles.contactSplit()[3] << ')' << endl;
        if (runTime.writeTime())
        {
            bundles.write();
        }
    }

    Info<< "End\n" << endl;
    return 0;
}


// ************************************************************************* //
