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
    once |F_k - F_k-1| <= forceTolerance |F_k| between outer iterations k-1
    and k, together with the residualControl criteria if any are given.

    Why: the SMC is a creeping flow (mu deltaT/(rho delta^2) ~ 1e5), for
    which the segregated pressure-velocity coupling converges only over
    outer iterations, at a rate of about 0.5 to 0.8 per iteration, and the
    initial residuals are a poor measure of that (they are small in the first
    iteration of a step and jump in the second); the force is the quantity
    the press controller acts on.

    Also: minOuterCorrectors (default 2) iterations at least.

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

        //- Least number of outer iterations before the force test
        label minOuterCorrectors_;

        //- Force of the last and the previous outer iteration
        scalar F_;
        scalar F0_;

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
            minOuterCorrectors_(2),
            F_(0),
            F0_(0),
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
            minOuterCorrectors_ =
                pimpleDict.lookupOrDefault<label>("minOuterCorrectors", 2);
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
            F0_ = F_;
            F_ = F;
            ++nF_;
        }

        //- Relative force change of the last outer iteration
        scalar forceChange() const
        {
            return nF_ >= 2 ? mag(F_ - F0_)/max(mag(F_), VSMALL) : GREAT;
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

            const bool forceConverged =
                nF_ >= minOuterCorrectors_
             && mesh_.time().timeIndex() == timeIndex_
             && forceChange() <= forceTolerance_;

            if (!forceConverged)
            {
                return false;
            }

            return residualControl_.empty() || pimpleControl::criteriaSatisfied();
        }
};

} // End namespace Foam

#endif

// ************************************************************************* //
