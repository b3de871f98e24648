// The bundles through the step's converged matrix flow; their drag acts on
// the matrix in the next step (UEqn.H, bundleCloud::reaction)
if (bundles.valid())
{
    bundles->move(U, alpha1, mu, runTime.deltaTValue());

    const vector drag(bundles->totalDrag());
    const vector reaction(bundles->totalReaction());
    const scalar lengthError = bundles->lengthError();
    const scalar bundleSeconds = bundles->cpuTime();
    const scalar matrixSeconds = runTime.elapsedCpuTime() - bundleSeconds;

    Info<< "Bundles: length error " << lengthError
        << ", drag " << drag << " N, power " << bundles->power()
        << " W, seconds matrix " << matrixSeconds << " bundles "
        << bundleSeconds << " (sample " << bundles->split()[0]
        << ", lengths " << bundles->split()[1] << ", contact "
        << bundles->split()[2] << ", drag and reaction "
        << bundles->split()[3] << "; lists reused "
        << bundles->reuseFraction() << ")";
    if (bundles->contacts())
    {
        Info<< ", contacts " << bundles->contacts() << " ("
            << bundles->toleratedContacts() << " initial overlaps tolerated; "
            << bundles->deepContacts()
            << " beyond them by > 10 % of the contact thickness, at most "
            << bundles->maxOverlap() << "; " << bundles->contactPairs()
            << " pairs, " << bundles->sweeps() << " sweeps, residual "
            << bundles->sweepResidual() << "; seconds finding "
            << bundles->contactSplit()[0] << ", lubrication "
            << bundles->contactSplit()[1] << ", sweeps "
            << bundles->contactSplit()[2] << ", statistics "
            << bundles->contactSplit()[3] << ")";
    }
    Info<< endl;

    if (bundlesDat.valid())
    {
        bundlesDat()
            << runTime.value() << ' ' << lengthError << ' '
            << drag.x() << ' ' << drag.y() << ' ' << drag.z() << ' '
            << bundles->power() << ' ' << reaction.x() << ' '
            << reaction.y() << ' ' << reaction.z() << ' '
            << matrixSeconds << ' ' << bundleSeconds << ' '
            << bundles->contacts() << ' ' << bundles->toleratedContacts() << ' '
            << bundles->deepContacts() << ' '
            << bundles->maxOverlap() << ' '
            << bundles->contactForce() << ' ' << bundles->lubricationForce()
            << ' ' << bundles->sweeps() << ' ' << bundles->sweepResidual()
            << endl;
    }

    if (runTime.writeTime())
    {
        bundles->write();
    }
}
