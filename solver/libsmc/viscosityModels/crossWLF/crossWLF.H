/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
-------------------------------------------------------------------------------
Class
    Foam::viscosityModels::crossWLF

Description
    Cross-WLF-like viscosity of the SMC paste (Meyer et al. 2022,
    docs/model.md §1.1; foamsmc/materials/viscosity.py:cross_wlf):

        eta(sr, T) = eta0(T)/(1 + (sr/shearRate0)^(1 - n)),
        eta0(T)    = D1 exp(-alpha1 (T - Tstar)/(alpha2 + T - Tstar)),
        nu         = eta/rho.

    sr is the equivalent shear rate of the docs/model.md, sqrt(2 D':D') with
    the deviator D' = D - tr(D)/3 I (deviatoricStrainRate), in the cells and
    on the boundary faces. OpenFOAM's strainRate() = sqrt(2 D:D) also counts
    the compaction rate tr(D) of a compressible SMC: sqrt(1.5) times sr in
    pure compaction, which would put eta too low.

    T is looked up from the registry by the name TName (default T); the model
    fails with a clear message if that field is absent (it is never replaced
    by a uniform Tstar silently). Temperatures in K (or Tstar and T both in
    degC); alpha2 is a temperature difference.

Usage
    In a phase of transportProperties:
    \verbatim
    smc
    {
        transportModel  crossWLF;
        crossWLFCoeffs
        {
            D1          72000;      // Pa s
            shearRate0  0.1;        // 1/s
            n           0.385;
            Tstar       313.88;     // K
            alpha1      7.94;
            alpha2      105.96;     // K
            rho         1480;       // kg/m3 (default: the phase's rho)
            TName       T;          // optional, default T
        }
        rho             1480;
    }
    \endverbatim

    n 1 and alpha1 0 give the constant viscosity eta = D1/2.

SourceFiles
    crossWLF.C

\*---------------------------------------------------------------------------*/

#ifndef crossWLF_H
#define crossWLF_H

#include "viscosityModel.H"
#include "dimensionedScalar.H"
#include "volFields.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace viscosityModels
{

/*---------------------------------------------------------------------------*\
                          Class crossWLF Declaration
\*---------------------------------------------------------------------------*/

class crossWLF
:
    public viscosityModel
{
    // Private data

        dictionary crossWLFCoeffs_;

        //- Viscosity scale D1 [Pa s]
        dimensionedScalar D1_;

        //- Transition shear rate [1/s]
        dimensionedScalar shearRate0_;

        //- Power-law index [-]
        dimensionedScalar n_;

        //- Reference temperature T* [K]
        dimensionedScalar Tstar_;

        //- WLF constant alpha1 [-]
        dimensionedScalar alpha1_;

        //- WLF constant alpha2 [K]
        dimensionedScalar alpha2_;

        //- Density converting eta to nu [kg/m3]
        dimensionedScalar rho_;

        //- Name of the temperature field
        word TName_;

        //- Kinematic viscosity
        volScalarField nu_;


    // Private Member Functions

        //- Read the coefficients (constructor and read())
        void readCoeffs(const dictionary& viscosityProperties);

        //- The temperature field from the registry (fails clearly if absent)
        const volScalarField& T() const;

        //- Calculate and return the kinematic viscosity
        tmp<volScalarField> calcNu() const;

        //- sqrt(2 D':D'), D' the deviatoric rate of strain
        tmp<volScalarField> deviatoricStrainRate() const;


public:

    //- Runtime type information
    TypeName("crossWLF");


    // Constructors

        //- Construct from components
        crossWLF
        (
            const word& name,
            const dictionary& viscosityProperties,
            const volVectorField& U,
            const surfaceScalarField& phi
        );


    //- Destructor
    virtual ~crossWLF() = default;


    // Member Functions

        //- Return the laminar viscosity
        virtual tmp<volScalarField> nu() const
        {
            return nu_;
        }

        //- Return the laminar viscosity for patch
        virtual tmp<scalarField> nu(const label patchi) const
        {
            return nu_.boundaryField()[patchi];
        }

        //- Correct the laminar viscosity
        virtual void correct()
        {
            nu_ = calcNu();
        }

        //- Read transportProperties dictionary
        virtual bool read(const dictionary& viscosityProperties);
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace viscosityModels
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
