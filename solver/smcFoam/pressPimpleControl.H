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
