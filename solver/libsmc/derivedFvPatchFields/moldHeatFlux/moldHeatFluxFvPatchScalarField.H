/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
-------------------------------------------------------------------------------
Class
    Foam::moldHeatFluxFvPatchScalarField

Group
    grpWallBoundaryConditions grpThermoBoundaryConditions

Description
    Heat exchange of the SMC with a mold of fixed temperature through a gap
    conductance k (model.md §4), on the SMC fraction alpha_f of the face
    (air faces are adiabatic):

        -kappa dT/dn = alpha_f k (T - Tmold),       n the outward normal.

    As a mixed condition, with the face balance
    kappa deltaCoeffs (T_c - T_b) = alpha_f k (T_b - Tmold):

        valueFraction = alpha_f k/(alpha_f k + kappa deltaCoeffs),
        refValue      = Tmold,
        refGrad       = 0.

    kappa is the patch value of the registered volScalarField named by the
    entry kappa (smcFoam registers the mixture conductivity as kappa).

Usage
    \table
        Property     | Description                     | Required | Default
        alpha        | SMC phase-fraction field        | no  | alpha.smc
        Tmold        | mold temperature [K]            | yes |
        conductance  | gap conductance k [W/(m2 K)]    | yes |
        kappa        | conductivity field              | no  | kappa
    \endtable

    \verbatim
    bottomMold
    {
        type        moldHeatFlux;
        alpha       alpha.smc;
        Tmold       418.15;
        conductance 403;
        kappa       kappa;
        value       uniform 297.15;
    }
    \endverbatim

SourceFiles
    moldHeatFluxFvPatchScalarField.C

\*---------------------------------------------------------------------------*/

#ifndef moldHeatFluxFvPatchScalarField_H
#define moldHeatFluxFvPatchScalarField_H

#include "mixedFvPatchFields.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

/*---------------------------------------------------------------------------*\
                Class moldHeatFluxFvPatchScalarField Declaration
\*---------------------------------------------------------------------------*/

class moldHeatFluxFvPatchScalarField
:
    public mixedFvPatchScalarField
{
    // Private data

        //- Name of the SMC phase fraction
        word alphaName_;

        //- Name of the conductivity field
        word kappaName_;

        //- Mold temperature [K]
        scalar Tmold_;

        //- Gap conductance [W/(m2 K)]
        scalar conductance_;


    // Private Member Functions

        //- The registered volScalarField of that name, or a clear error
        const volScalarField& lookupField(const word& fieldName) const;


public:

    //- Runtime type information
    TypeName("moldHeatFlux");


    // Constructors

        //- Construct from patch and internal field
        moldHeatFluxFvPatchScalarField
        (
            const fvPatch&,
            const DimensionedField<scalar, volMesh>&
        );

        //- Construct from patch, internal field and dictionary
        moldHeatFluxFvPatchScalarField
        (
            const fvPatch&,
            const DimensionedField<scalar, volMesh>&,
            const dictionary&
        );

        //- Construct by mapping onto a new patch
        moldHeatFluxFvPatchScalarField
        (
            const moldHeatFluxFvPatchScalarField&,
            const fvPatch&,
            const DimensionedField<scalar, volMesh>&,
            const fvPatchFieldMapper&
        );

        //- Construct as copy
        moldHeatFluxFvPatchScalarField
        (
            const moldHeatFluxFvPatchScalarField&
        );

        //- Construct and return a clone
        virtual tmp<fvPatchScalarField> clone() const
        {
            return tmp<fvPatchScalarField>
            (
                new moldHeatFluxFvPatchScalarField(*this)
            );
        }

        //- Construct as copy setting internal field reference
        moldHeatFluxFvPatchScalarField
        (
            const moldHeatFluxFvPatchScalarField&,
            const DimensionedField<scalar, volMesh>&
        );

        //- Construct and return a clone setting internal field reference
        virtual tmp<fvPatchScalarField> clone
        (
            const DimensionedField<scalar, volMesh>& iF
        ) const
        {
            return tmp<fvPatchScalarField>
            (
                new moldHeatFluxFvPatchScalarField(*this, iF)
            );
        }


    // Member Functions

        //- Update the value fraction from alpha and kappa
        virtual void updateCoeffs();

        //- Write
        virtual void write(Ostream&) const;
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
