/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
\*---------------------------------------------------------------------------*/

#include "pressController.H"
#include "Time.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
    defineTypeNameAndDebug(pressController, 0);
}

const Foam::Enum<Foam::pressController::controllerType>
Foam::pressController::controllerTypeNames
({
    { controllerType::exact, "exact" },
    { controllerType::pi, "pi" },
    { controllerType::piPaper, "pi_paper" },
});


const Foam::Enum<Foam::pressController::sensitivityType>
Foam::pressController::sensitivityTypeNames
({
    { sensitivityType::proportional, "proportional" },
    { sensitivityType::secant, "secant" },
});


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::pressController::readParameters()
{
    const dictionary& dict = *this;

    topPatch_ = dict.get<word>("topPatch");
    bottomPatch_ = dict.get<word>("bottomPatch");
    ventPatch_ = dict.lookupOrDefault<word>("ventPatch", "vent");
    ventOpenToEnd_ = dict.lookupOrDefault<scalar>("ventOpenToEnd", 0.5);
    widthScale_ = dict.get<scalar>("widthScale");
    profile_ = dict.get<List<Tuple2<scalar, scalar>>>("profile");
    maxForce_ = dict.get<scalar>("maxForce");
    controller_ = controllerTypeNames.lookupOrDefault
    (
        "controller",
        dict,
        controllerType::exact
    );
    sensitivityModel_ = sensitivityTypeNames.lookupOrDefault
    (
        "sensitivity",
        dict,
        sensitivityType::proportional
    );
    controlPeriod_ = dict.lookupOrDefault<scalar>("controlPeriod", 0.01);
    Pp_ = dict.lookupOrDefault<scalar>("Pp", 0.5);
    Pi_ = dict.lookupOrDefault<scalar>("Pi", 0.5);
    Kp_ = dict.lookupOrDefault<scalar>("Kp", 0.5);
    Ti_ = dict.lookupOrDefault<scalar>("Ti", 0.05);
    endAfterSwitch_ = dict.lookupOrDefault<scalar>("endAfterSwitch", 0);
    switchTolerance_ = dict.lookupOrDefault<scalar>("switchTolerance", 1e-3);
    forceConstraint_ = dict.lookupOrDefault<bool>("forceConstraint", true);
    constraintTolerance_ =
        dict.lookupOrDefault<scalar>("constraintTolerance", 2e-3);
    maxTrials_ = dict.lookupOrDefault<label>("maxTrials", 6);

    // The same checks as foamsmc/config/case.py (Press)
    if (profile_.empty())
    {
        FatalIOErrorInFunction(dict)
            << "profile: give at least one (gap speed) pair"
            << exit(FatalIOError);
    }
    forAll(profile_, i)
    {
        if (profile_[i].second() >= 0)
        {
            FatalIOErrorInFunction(dict)
                << "profile: closing speeds must be negative (the gap"
                << " shrinks), pair " << i << " is " << profile_[i]
                << exit(FatalIOError);
        }
        if (i > 0 && profile_[i].first() >= profile_[i-1].first())
        {
            FatalIOErrorInFunction(dict)
                << "profile: the gaps must decrease strictly from pair to"
                << " pair, got " << profile_[i-1] << " then " << profile_[i]
                << exit(FatalIOError);
        }
    }
    if
    (
        widthScale_ <= 0 || maxForce_ <= 0 || controlPeriod_ <= 0
     || Ti_ <= 0 || Kp_ < 0 || endAfterSwitch_ < 0
     || switchTolerance_ < 0 || switchTolerance_ >= 1
     || constraintTolerance_ <= 0 || maxTrials_ < 1
    )
    {
        FatalIOErrorInFunction(dict)
            << "need widthScale > 0, maxForce > 0, controlPeriod > 0, Ti > 0,"
            << " Kp >= 0, endAfterSwitch >= 0, 0 <= switchTolerance < 1,"
            << " constraintTolerance > 0, maxTrials >= 1"
            << exit(FatalIOError);
    }

    sensorNames_.clear();
    sensorX_.clear();
    const dictionary* sensorsPtr = dict.findDict("sensors");
    if (sensorsPtr)
    {
        // In the order of the file (the order of the columns of press.dat)
        for (const entry& e : *sensorsPtr)
        {
            sensorNames_.append(e.keyword());
            sensorX_.append(readScalar(e.stream()));
        }
    }
}


void Foam::pressController::accept
(
    const scalar hdot,
    const scalar F,
    const scalar dt
)
{
    const scalar e = (maxForce_ - F)/maxForce_;

    if (controller_ == controllerType::pi)
    {
        integral_ += dt*e/Ti_;
    }
    else if (controller_ == controllerType::piPaper)
    {
        epsSum_ += epsLast_*dt/2;
        epsLast_ = e*hdotM_;
    }
    hdotLast_ = hdot;
}


void Foam::pressController::decide(const scalar t, const scalar F)
{
    const scalar Tc = controlPeriod_;
    const scalar h0 = hdot_;
    scalar h1 = h0;

    if (controller_ == controllerType::piPaper)
    {
        h1 = hdotLast_ + Pp_*epsLast_ + Pi_*(epsSum_ + epsLast_*Tc/2);
    }
    else
    {
        // Linear model of the force at the end of the next period,
        // F_1(h1) = a + b h1 (see the class description)
        const scalar hRef = (mag(h0) > VSMALL ? h0 : hdotM_);
        const scalar Sp = F/hRef;      // proportional model F ~ hdot

        scalar a, b;
        if (sensitivityModel_ == sensitivityType::secant)
        {
            // F_1(h1) = F + drift T_c + G (h1 - h0)
            if (periodSensitivity_ == 0)
            {
                // at the switch: the drift of a compacting charge scales
                // with the speed
                const scalar Gr = drift_*Tc/hRef;
                periodSensitivity_ = (Gr*Sp > 0 ? Gr : Sp);
            }
            else if (mag(h0 - hdotHeld_) >= 0.01*mag(hdotHeld_))
            {
                // secant (Broyden) update from the miss of the prediction;
                // smaller speed changes drown in the noise of F
                periodSensitivity_ += (F - FPredicted_)/(h0 - hdotHeld_);
            }
            // the sign of the proportional model, 1e-3 to 5 times its size
            periodSensitivity_ = sign(Sp)*min
            (
                max(periodSensitivity_*sign(Sp), 1e-3*mag(Sp)),
                5*mag(Sp)
            );
            b = periodSensitivity_;
            a = F + drift_*Tc - b*h0;
            sensitivityUsed_ = b;
        }
        else
        {
            scalar S = Sp;
            if
            (
                haveSensitivity_
             && sensitivity_*Sp > 0
             && mag(sensitivity_) < 5*mag(Sp)
             && mag(sensitivity_) > 0.2*mag(Sp)
            )
            {
                S = sensitivity_;
            }
            sensitivityUsed_ = S;

            a = F - S*hRef;
            b = S + drift_*Tc/hRef;
            if (b*S <= 0)
            {
                // drift too strong to scale with the speed: keep it additive
                a = F + drift_*Tc - S*hRef;
                b = S;
            }
        }

        if (controller_ == controllerType::exact)
        {
            h1 = (maxForce_ - a)/b;

            // at most a factor 4 per period, never reversing the direction
            const scalar lo = min(4*hRef, 0.25*hRef);
            const scalar hi = max(4*hRef, 0.25*hRef);
            h1 = min(max(h1, lo), hi);
        }
        else
        {
            // hdot = hdot_m (I + c e_1), c = T_c/T_i + K_p,
            // e_1 = (maxForce - a - b h1)/maxForce: linear in h1
            const scalar c = Tc/Ti_ + Kp_;
            h1 =
                hdotM_*(integral_ + c*(maxForce_ - a)/maxForce_)
               /(1 + hdotM_*c*b/maxForce_);
        }
        FPredicted_ = a + b*h1;
        hdotHeld_ = h0;
    }

    hdot_ = h1;
    periodEnd_ = t + Tc;
}


Foam::scalar Foam::pressController::tEnd() const
{
    if (switched_ && endAfterSwitch_ > 0)
    {
        return tSwitch_ + endAfterSwitch_;
    }
    return GREAT;
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::pressController::pressController(const objectRegistry& obr)
:
    IOdictionary
    (
        IOobject
        (
            "pressProperties",
            obr.time().constant(),
            obr,
            IOobject::MUST_READ,
            IOobject::NO_WRITE
        )
    ),
    widthScale_(1),
    maxForce_(GREAT),
    controller_(controllerType::exact),
    controlPeriod_(0.01),
    Pp_(0.5),
    Pi_(0.5),
    Kp_(0.5),
    Ti_(0.05),
    endAfterSwitch_(0),
    switchTolerance_(1e-3),
    switched_(false),
    tSwitch_(0),
    periodEnd_(GREAT),
    hdot_(0),
    hdotM_(0),
    integral_(1),
    epsSum_(0),
    epsLast_(0),
    hdotLast_(0),
    havePrev_(false),
    tPrev_(0),
    FPrev_(0),
    hdotPrev_(0),
    tHold_(0),
    FHold_(0),
    drift_(0),
    haveSensitivity_(false),
    sensitivity_(0),
    sensitivityUsed_(0),
    sensitivityModel_(sensitivityType::proportional),
    periodSensitivity_(0),
    FPredicted_(0),
    hdotHeld_(0),
    forceConstraint_(true),
    constraintTolerance_(2e-3),
    maxTrials_(6),
    stepSensitivity_(0),
    trialIndex_(-1),
    nTrials_(0),
    trialHdot_(0),
    trialF_(0),
    haveLo_(false),
    haveHi_(false),
    hdotLo_(0),
    FLo_(0),
    hdotHi_(0),
    FHi_(0)
{
    readParameters();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::scalar Foam::pressController::profileSpeed(const scalar h) const
{
    // numpy.interp(h, gaps[::-1], speeds[::-1]): gaps decrease
    const label n = profile_.size();

    if (h >= profile_[0].first())
    {
        return profile_[0].second();
    }
    if (h <= profile_[n-1].first())
    {
        return profile_[n-1].second();
    }
    for (label i = 1; i < n; ++i)
    {
        const scalar g0 = profile_[i-1].first();
        const scalar g1 = profile_[i].first();
        if (h >= g1)
        {
            const scalar w = (h - g1)/(g0 - g1);
            return w*profile_[i-1].second() + (1 - w)*profile_[i].second();
        }
    }
    return profile_[n-1].second();
}


void Foam::pressController::start(const scalar t, const scalar h)
{
    switched_ = false;
    havePrev_ = false;
    hdot_ = profileSpeed(h);
    hdotLast_ = hdot_;
    tPrev_ = t;

    Info<< "Press: " << controllerName() << " control, maxForce "
        << maxForce_ << " N, control period " << controlPeriod_ << " s";
    if (endAfterSwitch_ > 0)
    {
        Info<< ", ends " << endAfterSwitch_ << " s after the switch";
    }
    Info<< nl << "Press: start at t = " << t << ", h = " << h
        << ", hdot = " << hdot_ << endl;
}


Foam::scalar Foam::pressController::limitDeltaT
(
    const scalar t,
    const scalar dt
) const
{
    if (!switched_)
    {
        // land on the predicted crossing of maxForce (not below 1e-3 dt)
        if (havePrev_ && drift_ > 0 && FPrev_ + drift_*dt > maxForce_)
        {
            const scalar dtHit = (maxForce_ - FPrev_)/drift_;
            return max(min(dt, dtHit), 1e-3*dt);
        }
        return dt;
    }

    // the constrained press decides every step: no period to land on
    const scalar target = constrained() ? tEnd() : min(periodEnd_, tEnd());
    const scalar remaining = target - t;

    if (remaining <= tSmall())
    {
        return dt;
    }

    // equal steps to the end of the period
    const label n = max(label(1), label(std::ceil(remaining/dt - 1e-6)));
    return remaining/n;
}


void Foam::pressController::update
(
    const scalar t,
    const scalar dt,
    const scalar h,
    const scalar F
)
{
    const scalar hdotStep = hdot_;

    // Drift dF/dt at fixed speed and sensitivity dF/dhdot at a speed change
    if (havePrev_ && t - tPrev_ > VSMALL)
    {
        const bool sameSpeed =
            mag(hdotStep - hdotPrev_)
         <= 1e-9*max(mag(hdotStep), mag(hdotPrev_));

        if (!switched_)
        {
            // velocity mode: the last step (lands the switch)
            drift_ = (F - FPrev_)/(t - tPrev_);
        }
        else if (sameSpeed)
        {
            // force mode: over the period, from its first step (whose force
            // carries the jump of the speed change) to now
            if (t - tHold_ > VSMALL)
            {
                drift_ = (F - FHold_)/(t - tHold_);
            }
        }
        else
        {
            // first step at a new speed: the jump of F, less the drift over
            // the step (scaled to the new speed), over the speed change.
            // Only changes of at least 2 % measure it above the noise of F.
            if (mag(hdotStep - hdotPrev_) >= 0.02*mag(hdotPrev_))
            {
                const scalar scale =
                    mag(hdotPrev_) > VSMALL ? hdotStep/hdotPrev_ : 1;
                sensitivity_ =
                    (F - FPrev_ - drift_*scale*(t - tPrev_))
                   /(hdotStep - hdotPrev_);
                haveSensitivity_ = true;
            }
        }
    }
    if (!havePrev_ || mag(hdotStep - hdotPrev_) > 1e-9*mag(hdotStep))
    {
        tHold_ = t;
        FHold_ = F;
    }

    if (!switched_)
    {
        // not on the first step of a run: it carries the impulsive start of
        // the charge from rest (U = 0), an inertial pressure ~ rho u X/deltaT
        if (havePrev_ && F >= (1 - switchTolerance_)*maxForce_)
        {
            switched_ = true;
            tSwitch_ = t;
            hdotM_ = profileSpeed(h);
            hdotLast_ = hdotStep;
            integral_ = 1;
            epsSum_ = 0;
            epsLast_ = 0;
            haveSensitivity_ = false;
            periodSensitivity_ = 0;

            Info<< "Press: switch to force control at t = " << t
                << ", h = " << h << ", F = " << F
                << " (hdot_m = " << hdotM_ << ")" << endl;

            decide(t, F);
            if (constrained())
            {
                // the first constrained step starts at the switch's speed
                hdot_ = hdotStep;
                stepSensitivity_ = 0;
            }
        }
        else
        {
            hdot_ = profileSpeed(h);
        }
    }
    else if (constrained())
    {
        // the next step starts from this step's speed corrected by its
        // miss (the step's slope; an extrapolation of the last speeds would
        // amplify their noise into an oscillation from step to step)
        accept(hdotStep, F, dt);
        hdot_ = limitTrial(hdotStep, hdotStep - (F - maxForce_)/slope(F, hdotStep));
        if (t >= periodEnd_ - tSmall())
        {
            periodEnd_ = t + controlPeriod_;
        }
    }
    else
    {
        accept(hdotStep, F, dt);

        if (t >= periodEnd_ - tSmall())
        {
            decide(t, F);
        }
    }

    havePrev_ = true;
    tPrev_ = t;
    FPrev_ = F;
    hdotPrev_ = hdotStep;
}


Foam::scalar Foam::pressController::slope
(
    const scalar F,
    const scalar hdot
) const
{
    // The measured dF/dhdot of a step, within 0.1 to 1 times F/hdot: a
    // compacting charge's step answers its speed mostly through the
    // compaction and the power-law friction of the step, a fraction of
    // F/hdot (until measured: F/hdot, viscous force ~ hdot). A secant
    // through two forces of unconverged outer iterations can come out far
    // smaller, and a small miss would then change the speed so much that
    // the step ends far from maxForce (docs/press.md)
    const scalar h = mag(hdot) > VSMALL ? hdot : -max(hdotFloor(), VSMALL);
    const scalar Sp = F/h;
    if (stepSensitivity_*Sp <= 0)
    {
        return Sp;
    }
    return sign(Sp)*min(max(mag(stepSensitivity_), 0.1*mag(Sp)), mag(Sp));
}


Foam::scalar Foam::pressController::limitTrial
(
    const scalar hdot,
    const scalar next
) const
{
    // at most a factor 2 per trial, never reversing the direction, and no
    // slower than 1e-6 of the profile speed at the switch: a charge whose
    // force creeps above maxForce at rest (the hold) would otherwise halve
    // the speed every step down to 0, where F/hdot is undefined
    return
        sign(hdot)
       *max
        (
            min(max(next*sign(hdot), 0.5*mag(hdot)), 2*mag(hdot)),
            hdotFloor()
        );
}


Foam::scalar Foam::pressController::constrain
(
    const label timeIndex,
    const scalar hdot,
    const scalar F
)
{
    if (timeIndex != trialIndex_)
    {
        trialIndex_ = timeIndex;
        nTrials_ = 0;
        haveLo_ = haveHi_ = false;
    }
    ++nTrials_;

    const scalar miss = F - maxForce_;
    if (miss < 0)
    {
        haveLo_ = true;
        hdotLo_ = hdot;
        FLo_ = F;
    }
    else
    {
        haveHi_ = true;
        hdotHi_ = hdot;
        FHi_ = F;
    }
    if (mag(miss) <= constraintTolerance_*maxForce_ || nTrials_ >= maxTrials_)
    {
        if (mag(miss) > constraintTolerance_*maxForce_)
        {
            Info<< "Press: force constraint missed by " << miss/maxForce_
                << " after " << nTrials_ << " trial speeds" << endl;
        }
        return hdot;
    }

    // the slope: this step's secant, else the last step's
    if (nTrials_ > 1 && mag(hdot - trialHdot_) > 1e-12*mag(hdot))
    {
        const scalar S = (F - trialF_)/(hdot - trialHdot_);
        if (S*F*hdot > 0)
        {
            stepSensitivity_ = S;
        }
    }
    const scalar S = slope(F, hdot);

    trialHdot_ = hdot;
    trialF_ = F;

    scalar hdotNew = limitTrial(hdot, hdot - miss/S);

    // Once bracketed, stay inside: the force of a trial is only as converged
    // as its outer iterations, and a secant through two noisy forces close
    // together extrapolates far out, where the outer iterations may diverge
    // (docs/press.md); regula falsi in the bracket
    if (haveLo_ && haveHi_)
    {
        const scalar a = min(hdotLo_, hdotHi_), b = max(hdotLo_, hdotHi_);
        if (hdotNew <= a || hdotNew >= b)
        {
            const scalar w = (maxForce_ - FLo_)/max(FHi_ - FLo_, SMALL*maxForce_);
            hdotNew = hdotLo_ + min(max(w, 0.1), 0.9)*(hdotHi_ - hdotLo_);
        }
    }

    Info<< "Press: force constraint, F/maxForce - 1 = " << miss/maxForce_
        << " at hdot = " << hdot << ", next trial hdot = " << hdotNew
        << " (dF/dhdot " << S << ")" << endl;

    return hdotNew;
}


bool Foam::pressController::finished(const scalar t) const
{
    return t >= tEnd() - tSmall();
}


void Foam::pressController::store(dictionary& d) const
{
    d.set("switched", switched_);
    d.set("tSwitch", tSwitch_);
    d.set("periodEnd", periodEnd_);
    d.set("hdot", hdot_);
    d.set("hdotM", hdotM_);
    d.set("integral", integral_);
    d.set("epsSum", epsSum_);
    d.set("epsLast", epsLast_);
    d.set("hdotLast", hdotLast_);
    d.set("havePrev", havePrev_);
    d.set("tPrev", tPrev_);
    d.set("FPrev", FPrev_);
    d.set("hdotPrev", hdotPrev_);
    d.set("tHold", tHold_);
    d.set("FHold", FHold_);
    d.set("drift", drift_);
    d.set("haveSensitivity", haveSensitivity_);
    d.set("sensitivity", sensitivity_);
    d.set("sensitivityUsed", sensitivityUsed_);
    d.set("periodSensitivity", periodSensitivity_);
    d.set("FPredicted", FPredicted_);
    d.set("hdotHeld", hdotHeld_);
    d.set("stepSensitivity", stepSensitivity_);
}


void Foam::pressController::restore(const dictionary& d)
{
    switched_ = d.get<bool>("switched");
    tSwitch_ = d.get<scalar>("tSwitch");
    periodEnd_ = d.get<scalar>("periodEnd");
    hdot_ = d.get<scalar>("hdot");
    hdotM_ = d.get<scalar>("hdotM");
    integral_ = d.get<scalar>("integral");
    epsSum_ = d.get<scalar>("epsSum");
    epsLast_ = d.get<scalar>("epsLast");
    hdotLast_ = d.get<scalar>("hdotLast");
    havePrev_ = d.get<bool>("havePrev");
    tPrev_ = d.get<scalar>("tPrev");
    FPrev_ = d.get<scalar>("FPrev");
    hdotPrev_ = d.get<scalar>("hdotPrev");
    tHold_ = d.get<scalar>("tHold");
    FHold_ = d.get<scalar>("FHold");
    drift_ = d.get<scalar>("drift");
    haveSensitivity_ = d.get<bool>("haveSensitivity");
    sensitivity_ = d.get<scalar>("sensitivity");
    sensitivityUsed_ = d.get<scalar>("sensitivityUsed");
    periodSensitivity_ = d.getOrDefault<scalar>("periodSensitivity", 0);
    FPredicted_ = d.getOrDefault<scalar>("FPredicted", 0);
    hdotHeld_ = d.getOrDefault<scalar>("hdotHeld", 0);
    stepSensitivity_ = d.getOrDefault<scalar>("stepSensitivity", 0);

    Info<< "Press: restart in " << (switched_ ? "force" : "velocity")
        << " mode at hdot = " << hdot_;
    if (switched_)
    {
        Info<< ", switched at t = " << tSwitch_;
    }
    Info<< endl;
}


// ************************************************************************* //
