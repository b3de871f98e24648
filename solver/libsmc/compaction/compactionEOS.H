/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
-------------------------------------------------------------------------------
Class
    Foam::compactionEOS

Description
    The compaction equation of state of the SMC (model.md §1.2;
    foamsmc/materials/compaction.py): the density rho = rho0 exp(-E(p)) from
    the Hencky strain E = ln(rho0/rho) <= 0 at which the material card's
    curve p(E) reaches the pressure p. build-case samples the card's
    (monotone, PCHIP or linear) curve as (p E) pairs; between them E(p) is
    linear, beyond the last pair it continues with the last slope, and below
    p = 0 the material carries no tension: E = -p/tensionModulus, or E = 0
    (rho = rho0) with tensionModulus 0. With incompressible yes the SMC keeps
    rho0 (psi = 0: the pressure is the constraint's, as in interFoam).

Usage
    constant/compactionProperties:
    \verbatim
    rho0            1480;           // kg/m3, the stack's density
    tensionModulus  0;              // Pa
    incompressible  no;             // optional; yes: rho = rho0, no table needed
    table           ( (0 0) (631000 -0.0668) ... );   // (p E), p increasing
    \endverbatim

SourceFiles
    compactionEOS.C

\*---------------------------------------------------------------------------*/

#ifndef compactionEOS_H
#define compactionEOS_H

#include "IOdictionary.H"
#include "volFields.H"
#include "Tuple2.H"

namespace Foam
{

/*---------------------------------------------------------------------------*\
                        Class compactionEOS Declaration
\*---------------------------------------------------------------------------*/

class compactionEOS
:
    public IOdictionary
{
    // Private data

        scalar rho0_;
        scalar tensionModulus_;
        bool incompressible_;


    // Private Member Functions

        //- The table segment [i-1, i] of a pressure p > 0 (the last one
        //  beyond the table)
        label segment(const scalar p) const;
        scalarList p_;
        scalarList E_;


public:

    TypeName("compactionEOS");


    // Constructors

        //- Read constant/compactionProperties
        explicit compactionEOS(const objectRegistry& obr);


    //- Destructor
    virtual ~compactionEOS() = default;


    // Member Functions

        scalar rho0() const { return rho0_; }

        bool incompressible() const { return incompressible_; }

        //- Hencky strain E(p) <= 0 (p in Pa)
        scalar strain(const scalar p) const;

        //- FatalError naming the cell, place and time if p[celli] is not
        //  finite or its strain E beyond the EOS's range (diverged iterations)
        void checkRange
        (
            const volScalarField& p,
            const label celli,
            const scalar E
        ) const;

        //- dE/dp (1/Pa), <= 0
        scalar dStrainDp(const scalar p) const;

        //- Density (kg/m3)
        scalar rho(const scalar p) const
        {
            return rho0_*Foam::exp(-strain(p));
        }

        //- Compressibility drho/dp (s2/m2), >= 0
        scalar psi(const scalar p) const
        {
            return -rho(p)*dStrainDp(p);
        }

        //- rho and the linearisation psi (see the .C) of the pressure
        //  field p, cells and boundary faces
        void correct
        (
            const volScalarField& p,
            volScalarField& rho,
            volScalarField& psi
        ) const;
};


} // End namespace Foam

#endif

// ************************************************************************* //
