/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
-------------------------------------------------------------------------------
Class
    Foam::pressController

Description
    The virtual press of smcFoam, mirroring foamsmc/press.py (docs/model.md
    2.1, docs/press.md), read from constant/pressProperties.

    Velocity mode (all controllers, until F reaches maxForce): the closing
    speed of a time step is the profile's speed at the gap h at the start of
    the step, linearly interpolated between the (h_i, hdot_i) pairs (gaps
    decreasing, constant beyond the ends). The time step is cut so that the
    step lands on the predicted crossing of maxForce (from dF/dt of the last
    step); the controller switches when F >= (1 - switchTolerance) maxForce.

    Force mode: the press holds a closing speed over a control period
    (controlPeriod) and chooses the next one from the state at the period's
    end; the solver's time steps land on the period ends. Closing speeds are
    negative; hdot_m is the profile speed at the switch.

    - exact (forceConstraint yes, the default): F = maxForce at the end of
      every time step. The creeping flow of a step is quasi-static, so the
      closing speed is one more unknown of the step's outer iterations:
      once the force has converged at a trial speed, constrain() gives the
      next trial by a secant step on hdot (the slope dF/dhdot of this
      step's trials, else the last step's; at the switch F/hdot), until
      |F - maxForce| <= constraintTolerance maxForce (default 2e-3, twice the
      force tolerance of the outer iterations) or
      maxTrials (default 6) trials. A step starts from the last step's
      speed corrected by its miss.
    - exact with forceConstraint no: dead-beat force control at the end of
      every period by a per-period Newton/secant update on a linear model
      of the force at the end of the next period,

          F_1(hdot_1) = F_0 + S (hdot_1 - hdot_0) + r T_c hdot_1/hdot_0,

      with S = dF/dhdot measured at the last change of speed of at least
      2 % (the jump of F over the first step at the new speed, corrected by
      the drift) and r = dF/dt at fixed speed (over the period, from its
      first step on), r scaled with the speed (viscous force ~ speed). S falls back to the
      proportional model F/hdot when no measurement is available or the
      measurement is off by more than a factor 5 (or of the wrong sign). The
      speed may change by at most a factor 4 per period. F returns to
      maxForce within a few periods (one, if F is proportional to hdot).
    - sensitivity secant (optional, for exact and pi): instead, the model
      F_1(hdot_1) = F_0 + r T_c + G (hdot_1 - hdot_0), G the period's
      sensitivity: G = r T_c/hdot_0 at the switch (the drift of a compacting
      charge scales with the speed), then a secant (Broyden) update after
      every period from the miss of its prediction, when the speed changed
      by 1 % or more; G keeps the sign of F/hdot, within 1e-3 to 5 times its
      size. The proportional model overestimates by far the sensitivity of
      a charge whose force is compaction pressure and power-law friction
      (the force then overshoots maxForce and falls below it); it suits a
      charge whose force is the fiber stress, where the secant model,
      chasing the noise of F and the negative stiffness of a shear-thinning
      charge, runs away (docs/press.md).
    - pi: press.py's continuous PI on e = (maxForce - F)/maxForce,
      hdot = hdot_m (I + T_c e/T_i + K_p e), I = 1 at the switch and
      I += dt e/T_i over each accepted time step. press.py applies it
      implicitly (e at the end of the period); here e at the end of the
      period is predicted by the same linear model as for exact.
    - pi_paper: the paper's law, explicit in the history:
      hdot_{l+1} = hdot_l + P_p eps_l + P_i (sum (eps_i/2) dt + eps_l T_c/2),
      eps = e hdot_m, one increment per period, the sums over time steps.

    The run ends endAfterSwitch after the switch (finished()).

Usage
    constant/pressProperties:
    \verbatim
    topPatch        topMold;
    bottomPatch     bottomMold;
    ventPatch       vent;                   // optional, default vent
    ventOpenToEnd   0.5;                    // optional: the run ends when less of
                                            // the vent is open (the tool is full)
    widthScale      9;                      // tool width / strip width
    profile         ( (0.01 -0.001) (0 -0.001) );   // (gap speed), gaps decreasing
    maxForce        4.4e6;
    controller      exact;                  // exact | pi | pi_paper
    forceConstraint yes;                    // optional (exact): F = maxForce every step
    constraintTolerance 2e-3;               // optional
    maxTrials       6;                      // optional: trial speeds per step
    sensitivity     proportional;           // optional: proportional | secant
    controlPeriod   0.01;
    Pp 0.5; Pi 0.5; Kp 0.5; Ti 0.05;
    endAfterSwitch  8;                      // 0: run to endTime
    switchTolerance 1e-3;                   // optional
    sensors         { P1 0.032; P2 0.146; } // x positions on the bottom mold
    \endverbatim

SourceFiles
    pressController.C

\*---------------------------------------------------------------------------*/

#ifndef pressController_H
#define pressController_H

#include "IOdictionary.H"
#include "Tuple2.H"
#include "Enum.H"
#include "scalarList.H"
#include "wordList.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

/*---------------------------------------------------------------------------*\
                       Class pressController Declaration
\*---------------------------------------------------------------------------*/

class pressController
:
    public IOdictionary
{
public:

    //- The force-control laws
    enum class controllerType
    {
        exact,
        pi,
        piPaper
    };

    static const Enum<controllerType> controllerTypeNames;

    //- How exact and pi estimate the force's response to the speed
    enum class sensitivityType
    {
        proportional,
        secant
    };

    static const Enum<sensitivityType> sensitivityTypeNames;


private:

    // Parameters

        word topPatch_;
        word bottomPatch_;
        word ventPatch_;

        //- Open fraction of the vent below which the tool is full
        scalar ventOpenToEnd_;
        scalar widthScale_;

        //- Profile pairs (gap, speed), gaps decreasing
        List<Tuple2<scalar, scalar>> profile_;

        scalar maxForce_;
        controllerType controller_;
        scalar controlPeriod_;
        scalar Pp_;
        scalar Pi_;
        scalar Kp_;
        scalar Ti_;
        scalar endAfterSwitch_;
        scalar switchTolerance_;

        wordList sensorNames_;
        scalarList sensorX_;

        //- exact: the force held at every step by the step's speed
        bool forceConstraint_;
        scalar constraintTolerance_;
        label maxTrials_;


    // State

        //- Force mode
        bool switched_;

        //- Time of the switch
        scalar tSwitch_;

        //- End of the current control period
        scalar periodEnd_;

        //- Closing speed of the next time step
        scalar hdot_;

        //- Profile speed at the switch
        scalar hdotM_;

        //- I of the continuous PI
        scalar integral_;

        //- Sum of eps_i dt/2 of the paper's law
        scalar epsSum_;

        //- Last eps of the paper's law
        scalar epsLast_;

        //- Last accepted closing speed
        scalar hdotLast_;

        //- Previous accepted step
        bool havePrev_;
        scalar tPrev_;
        scalar FPrev_;
        scalar hdotPrev_;

        //- First step at the current speed (time, force)
        scalar tHold_;
        scalar FHold_;

        //- dF/dt at fixed speed (velocity mode: the last step; force
        //  mode: since the first step at the current speed)
        scalar drift_;

        //- Measured dF/dhdot (valid if haveSensitivity_)
        bool haveSensitivity_;
        scalar sensitivity_;

        //- dF/dhdot used by the last decision
        scalar sensitivityUsed_;

        //- sensitivity secant: the period's dF_1/dhdot_1 (0 until the
        //  switch), the force predicted for the end of the current period
        //  and the speed of the period before it
        sensitivityType sensitivityModel_;
        scalar periodSensitivity_;
        scalar FPredicted_;
        scalar hdotHeld_;

        //- Force constraint: dF/dhdot of a step at fixed old state (the last
        //  step's secant; 0 until measured), the step's last converged trial
        //  (speed, force) and the number of trials so far
        scalar stepSensitivity_;
        label trialIndex_;
        label nTrials_;
        scalar trialHdot_;
        scalar trialF_;

        //- This step's trial speeds that gave a force below (Lo) and above
        //  (Hi) maxForce: the root is between them (|F| grows with |hdot|)
        bool haveLo_, haveHi_;
        scalar hdotLo_, FLo_, hdotHi_, FHi_;


    // Private Member Functions

        //- Read and check the parameters
        void readParameters();

        //- Time tolerance
        scalar tSmall() const
        {
            return 1e-8*controlPeriod_;
        }

        //- Record an accepted force-mode step (press.py: accept)
        void accept(const scalar hdot, const scalar F, const scalar dt);

        //- Closing speed of the next control period
        void decide(const scalar t, const scalar F);

        //- End of the run after the switch (GREAT if none)
        scalar tEnd() const;

        //- Force constraint: the slowest closing speed, 1e-6 of the
        //  profile speed at the switch (the press at rest in the hold)
        scalar hdotFloor() const
        {
            return 1e-6*mag(hdotM_);
        }

        //- Force constraint: dF/dhdot of a step for force F at speed hdot
        scalar slope(const scalar F, const scalar hdot) const;

        //- Force constraint: the speed next, at most a factor 2 from hdot,
        //  at least 1e-6 of the switch's profile speed
        scalar limitTrial(const scalar hdot, const scalar next) const;


public:

    //- Runtime type information
    TypeName("pressController");


    // Constructors

        //- Read constant/pressProperties of the registry (the mesh)
        explicit pressController(const objectRegistry& obr);


    //- Destructor
    virtual ~pressController() = default;


    // Member Functions

        // Parameters

            const word& topPatch() const { return topPatch_; }
            const word& bottomPatch() const { return bottomPatch_; }
            const word& ventPatch() const { return ventPatch_; }
            scalar ventOpenToEnd() const { return ventOpenToEnd_; }
            scalar widthScale() const { return widthScale_; }
            scalar maxForce() const { return maxForce_; }
            const wordList& sensorNames() const { return sensorNames_; }
            const scalarList& sensorX() const { return sensorX_; }
            word controllerName() const
            {
                return controllerTypeNames[controller_];
            }

        // State

            //- Closing speed for the next time step [m/s]
            scalar speed() const { return hdot_; }

            //- Force mode?
            bool switched() const { return switched_; }

            //- "velocity" or "force"
            word mode() const { return switched_ ? "force" : "velocity"; }

            //- Time of the switch (-1 before)
            scalar switchTime() const { return switched_ ? tSwitch_ : -1; }

            //- Profile speed at the switch
            scalar hdotM() const { return hdotM_; }

            //- dF/dhdot of the last force-mode decision
            scalar sensitivity() const { return sensitivityUsed_; }

            //- dF/dt at fixed speed, latest estimate
            scalar drift() const { return drift_; }


        // Control

            //- The profile's closing speed at gap h
            scalar profileSpeed(const scalar h) const;

            //- Start at time t with gap h (velocity mode)
            void start(const scalar t, const scalar h);

            //- Largest time step from t, given the step dt the solver wants:
            //  lands on the predicted switch, on period ends and on the end
            //  of the run
            scalar limitDeltaT(const scalar t, const scalar dt) const;

            //- After an accepted time step ending at t, of size dt, at gap h
            //  with compression force F: record it, switch if F reached
            //  maxForce, choose the speed of the next step
            void update
            (
                const scalar t,
                const scalar dt,
                const scalar h,
                const scalar F
            );

            //- True once the run is endAfterSwitch past the switch
            bool finished(const scalar t) const;

            //- Does the step's speed solve F = maxForce (exact, switched)?
            bool constrained() const
            {
                return
                    switched_ && forceConstraint_
                 && controller_ == controllerType::exact;
            }

            //- Force constraint: the trial speed to try next in time step
            //  timeIndex, given the force F converged at trial speed hdot;
            //  hdot itself when F is within the tolerance or the trials are
            //  spent
            scalar constrain
            (
                const label timeIndex,
                const scalar hdot,
                const scalar F
            );

            //- The speed a step actually closed at (constrained steps)
            void setSpeed(const scalar hdot)
            {
                hdot_ = hdot;
            }


        // Restart

            //- Write the controller's state (mode, speeds, history) into d:
            //  smcFoam keeps it in <time>/uniform/pressState
            void store(dictionary& d) const;

            //- Continue from a state written by store() (after start())
            void restore(const dictionary& d);
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
