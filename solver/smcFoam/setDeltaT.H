// Time step: the Courant limits of VoF/setDeltaT.H act on dtFree, the step
// the solver would take without the press, up to maxDeltaT (maxDeltaTFilled
// in the hold: switched and the tool filled); the press then cuts it to land on the switch,
// the control-period ends, the write times and the end of the run (without
// Time's write-time adjustment, which may lengthen a step).
if (adjustTimeStep)
{
    const scalar maxDeltaTFact =
        min(maxCo/(CoNum + SMALL), maxAlphaCo/(alphaCoNum + SMALL));

    // Courant numbers of the last (actual) step relative to dtFree
    const scalar fact = maxDeltaTFact*runTime.deltaTValue()/dtFree;
    const scalar deltaTFact = min(min(fact, 1.0 + 0.1*fact), 1.2);

    // the hold: force control with the tool filled
    const scalar maxDeltaTNow =
        filled && press.switched()
      ? runTime.controlDict().lookupOrDefault<scalar>("maxDeltaTFilled", maxDeltaT)
      : maxDeltaT;
    dtFree = min(deltaTFact*dtFree, maxDeltaTNow);

}
runTime.setDeltaT(dtFree, false);

runTime.setDeltaT
(
    press.limitDeltaT(runTime.value(), runTime.deltaTValue()),
    false
);

// Land on a time within the next two steps by equal steps
auto landOn = [&runTime](const scalar target)
{
    const scalar remaining = target - runTime.value();
    const scalar dt = runTime.deltaTValue();
    if (remaining > 1e-9*dt && remaining < 2*dt)
    {
        runTime.setDeltaT(remaining/std::ceil(remaining/dt - 1e-9), false);
    }
};

// Land on the write times, the multiples of writeInterval (writeControl
// adjustable): not by Time's adjustment, which counts write times from the
// start time, so that a run restarted from a write time takes the
// uninterrupted run's steps
if (adjustTimeStep && runTime.controlDict().get<word>("writeControl") == "adjustable")
{
    const scalar w = runTime.controlDict().get<scalar>("writeInterval");
    landOn(w*(std::floor(runTime.value()/w*(1 + 1e-12) + 1e-9) + 1));
}

// Land on endTime: Time::run() ends a run within half a step of it, so a
// run could stop short of its endTime (and a restart then drifts off the
// write times)
{
    landOn(runTime.endTime().value());

    // The step that ends the run is written whatever the write interval:
    // a run that stops at endTime keeps its last state (a restart and post
    // need it, and reconstructPar needs a time to reconstruct)
    if
    (
        runTime.endTime().value() - runTime.value()
      < 1.5*runTime.deltaTValue()
    )
    {
        runTime.writeOnce();
    }
}

Info<< "deltaT = " <<  runTime.deltaTValue() << endl;
