// A diverged outer iteration stops the run with where and when (the times
// written before are kept): a force or velocity that is not finite, or a
// speed beyond maxVelocity (PIMPLE entry, default 1e3 m/s, far beyond any
// molding flow; compactionEOS checks the pressure the same way)
{
    const scalarField magU(mag(U.primitiveField()));
    label worst = -1;
    scalar largest = 0;
    forAll(magU, celli)
    {
        if (!std::isfinite(magU[celli]))
        {
            worst = celli;
            largest = GREAT;
            break;
        }
        if (magU[celli] > largest)
        {
            worst = celli;
            largest = magU[celli];
        }
    }
    const bool forceBad = !std::isfinite(pimple.force());
    const scalar globalLargest = returnReduce(largest, maxOp<scalar>());
    if (forceBad || globalLargest > maxVelocity)
    {
        if (worst >= 0 && largest == globalLargest)
        {
            Pout<< "smcFoam: the largest speed, "
                << (largest == GREAT ? word("not finite") : Foam::name(largest))
                << " m/s, in cell " << worst << " at " << mesh.C()[worst] << " m"
                << endl;
        }
        FatalErrorInFunction
            << "the pressure-velocity iterations diverged at t = "
            << runTime.timeName() << " s, outer iteration "
            << pimple.corr() << ": press force " << pimple.force()
            << " N, largest speed "
            << (globalLargest == GREAT ? word("not finite") : Foam::name(globalLargest))
            << " m/s (limit maxVelocity " << maxVelocity << " m/s in "
            << "system/fvSolution PIMPLE). Try a smaller maxDeltaT "
            << "(numerics.foam.max_delta_t) or a smaller pressure relaxation "
            << "(numerics.foam.pressure_relaxation); the times written so far "
            << "are kept" << exit(FatalError);
    }
}
