// The exact press holds the force at every step: the closing speed is one
// more unknown of the step's outer iterations. Once the force has converged
// at a trial speed, the controller's secant step gives the next trial; the
// flow is scaled to it (creeping: U ~ hdot) and the mesh closed again from
// the step's start, and the outer iterations go on from there.
if (press.constrained() && pimple.forceConverged() && !pimple.finalIter())
{
    const scalar hdotNew =
        press.constrain(runTime.timeIndex(), hdot, pimple.force());

    if (hdotNew != hdot)
    {
        if (scaleFlowWithSpeed)
        {
            const scalar r = hdotNew/hdot;
            U.primitiveFieldRef() *= r;
            Uf *= r;
        }
        hdot = hdotNew;
        press.setSpeed(hdot);

        #include "squeezeMesh.H"

        pimple.restartForceWindow();
    }
}
