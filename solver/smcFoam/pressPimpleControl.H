/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
-------------------------------------------------------------------------------
Class
    Foam::pressPimpleControl

Description
    pimpleControl whose outer (PIMPLE) iterations can also stop when the
    press force has converged: PIMPLE entry forceTolerance (default 0: off)
    ends the outer loop (after one final iteration, as residualControl does)
    once the relative force change |F_k - F_k-1|/|F_k| stayed below
    forceTolerance over the last forceWindow (default 5) outer iterations,
    together with the residualControl criteria if any are given.

    Why: the SMC is a creeping flow (mu deltaT/(rho delta^2) ~ 1e5), for
    which the segregated pressure-velocity coupling converges only over
    outer iterations, and the initial residuals are a poor measure of that
    (they are small in the first iteration of a step and jump in the
    second); the force is the quantity the press controller acts on. The
    force converges as a slowly damped oscillation (a period of about 20
    outer iterations, docs/foam.md): a test on the last change alone stops at
    its turning points, where the change passes through zero while the
    force is still off by the amplitude. Over a window of W iterations
    near a turning point the change reaches about 2 pi W/(4 P) of the
    amplitude (P the period), so the window bounds the amplitude by about
    4 forceTolerance for W = 5, P = 20.

    A slow mode that decays geometrically, F_k = F + c r^k, changes the
    force by only (1 - r) of the distance left per iteration, and the test
    passes 1/(1 - r) times too early (r = 0.96 to 0.996 on the trials:
    docs/foam.md, Outer iterations). forceError() estimates that distance,
    the change over 1 - r, r the ratio of the last changes summed over up to
    a window to the ones before; the log shows it after every iteration.

\*---------------------------------------------------------------------------*/

#ifndef pressPimpleControl_H
#define pressPimpleControl_H

#include "pimpleControl.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

class pressPimpleControl
:
    public pimpleControl
{
    // Private data

        //- Relative tolerance on the force change between outer iterations
        scalar forceTolerance_;

        //- Number of outer iterations the force change must stay small
        label forceWindow_;

        //- Force of the last outer iteration
        scalar F_;

        //- Force change of the last outer iteration
        scalar dF_;

        //- Force changes of this trial's outer iterations, the last
        //  2 forceWindow
        DynamicList<scalar> changes_;

        //- Outer iterations since the force change last exceeded the
        //  tolerance
        label nSmall_;

        //- Number of forces stored in this time step
        label nF_;

        //- Time index of the stored forces
        label timeIndex_;


public:

    // Constructors

        explicit pressPimpleControl(fvMesh& mesh)
        :
            pimpleControl(mesh),
            forceTolerance_(0),
            forceWindow_(5),
            F_(0),
            dF_(0),
            nSmall_(0),
            nF_(0),
            timeIndex_(-1)
        {
            read();
        }


    // Member Functions

        virtual bool read()
        {
            if (!pimpleControl::read())
            {
                return false;
            }
            const dictionary pimpleDict(dict());
            forceTolerance_ =
                pimpleDict.lookupOrDefault<scalar>("forceTolerance", 0);
            forceWindow_ =
                max(pimpleDict.lookupOrDefault<label>("forceWindow", 5), 1);
            return true;
        }

        //- Record the force at the end of an outer iteration
        void storeForce(const scalar F)
        {
            const label ti = mesh_.time().timeIndex();
            if (ti != timeIndex_)
            {
                timeIndex_ = ti;
                nF_ = 0;
            }
            dF_ = F - F_;
            F_ = F;
            ++nF_;
            if (nF_ >= 2)
            {
                changes_.append(dF_);
                if (changes_.size() > 2*forceWindow_)
                {
                    changes_.remove(0);
                }
            }
            else
            {
                changes_.clear();
            }
            // forceChange() is GREAT for the first force of a step
            nSmall_ = forceChange() <= forceTolerance_ ? nSmall_ + 1 : 0;
        }

        //- Force of the last outer iteration
        scalar force() const
        {
            return F_;
        }

        //- Has the force stayed within the tolerance over the window?
        bool forceConverged() const
        {
            return
                forceTolerance_ > 0
             && mesh_.time().timeIndex() == timeIndex_
             && nSmall_ >= forceWindow_;
        }

        //- The problem changed (a new trial speed): the force must
        //  converge anew
        void restartForceWindow()
        {
            nSmall_ = 0;
            nF_ = 0;
            changes_.clear();
        }

        //- Decay ratio of the force changes: the last ones summed over the
        //  window against the ones before (0 until there are enough)
        scalar forceDecay() const
        {
            const label n = changes_.size()/2;
            if (n < 1)
            {
                return 0;
            }
            scalar last = 0, before = 0;
            for (label i = 0; i < n; ++i)
            {
                last += changes_[changes_.size() - 1 - i];
                before += changes_[changes_.size() - 2 - i];
            }
            return mag(before) > VSMALL ? last/before : 0;
        }

        //- Estimated relative distance of the force from its converged
        //  value: the last change over 1 - r for a monotone decay (r in
        //  [0, 1), at most 1000 times the change), the change for an
        //  oscillating one
        scalar forceError() const
        {
            const scalar change = forceChange();
            if (change >= GREAT)
            {
                return change;
            }
            if (changes_.size() < 2*min(forceWindow_, 2))
            {
                return GREAT;
            }
            const scalar r = forceDecay();
            return r > 0 ? change*min(1/(1 - min(r, 0.999)), 1000.0) : change;
        }

        //- Relative force change of the last outer iteration
        scalar forceChange() const
        {
            return nF_ >= 2 ? mag(dF_)/max(mag(F_), VSMALL) : GREAT;
        }

        virtual bool criteriaSatisfied()
        {
            if (forceTolerance_ <= 0)
            {
                return pimpleControl::criteriaSatisfied();
            }

            // no checks on the first iteration nor on the final one
            if (corr_ == 1 || finalIter())
            {
                return false;
            }

            if (!forceConverged())
            {
                return false;
            }

            return residualControl_.empty() || pimpleControl::criteriaSatisfied();
        }
};

} // End namespace Foam

#endif

// ************************************************************************* //
