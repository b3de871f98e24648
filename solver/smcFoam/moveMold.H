// The step's closing speed hdot (< 0), the press's, and the gap closed at it
// (squeezeMesh.H) from the gap at the start of the step, hStart.
hStart = h;
{
    const scalar hdotOld = hdot;
    hdot = press.speed();

    // A new closing speed (the controller's): the creeping flow and its
    // pressure scale with the speed, so the outer iterations start from the
    // last flow scaled rather than from one that no longer fits the molds
    // (with the fiber stress, the force of an unscaled start is far off and
    // the step's outer iterations do not recover it). PIMPLE entry
    // scaleFlowWithSpeed, default yes.
    if
    (
        hdotOld != 0 && hdot != hdotOld
     && scaleFlowWithSpeed
    )
    {
        const scalar r = hdot/hdotOld;
        U.primitiveFieldRef() *= r;
        Uf *= r;
        p_rgh.primitiveFieldRef() *= r;
        p == p_rgh + rho*gh;
    }
    #include "squeezeMesh.H"
}
