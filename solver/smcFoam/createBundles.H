// Fiber bundles (libsmc bundleCloud), only when the case has them
// (constant/bundleProperties and constant/bundles.csv, foamsmc build-case);
// without them smcFoam is the macroscale model alone.
// postProcessing/bundles.dat: per step the bundles' length error, total drag
// and its power, the CPU split between the matrix and the bundles, and the
// bundles' contact (pairs touching, initial overlaps still tolerated, pairs
// beyond them by more than 10 % of the contact thickness, the largest
// overlap beyond them relative to it, sums of the normal and the lubrication
// forces' magnitudes, the sweeps and the last sweep's largest correction
// relative to the contact thickness). A restart appends, as
// to press.dat; the CPU seconds count from the restart.

autoPtr<bundleCloud> bundles;
autoPtr<OFstream> bundlesDat;

// (the case's constant/: a decomposed run's processor folders have none)
if (isFile(runTime.globalPath()/runTime.constant()/"bundleProperties"))
{
    bundles.reset(new bundleCloud(mesh));

    if (Pstream::master())
    {
        const fileName dir(runTime.globalPath()/"postProcessing");
        mkDir(dir);
        const bool append = restart && isFile(dir/"bundles.dat");
        bundlesDat.reset
        (
            new OFstream
            (
                dir/"bundles.dat",
                IOstream::ASCII,
                IOstream::currentVersion,
                IOstream::UNCOMPRESSED,
                append
            )
        );
        if (!append)
        {
            bundlesDat()
                << "# t(s) lengthError dragX(N) dragY(N) dragZ(N) power(W)"
                << " reactionX(N) reactionY(N) reactionZ(N)"
                << " matrixSeconds bundleSeconds contacts toleratedContacts deepContacts overlap"
                << " contactForce(N) lubricationForce(N) sweeps sweepResidual"
                << nl;
        }
    }
}
