/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
-------------------------------------------------------------------------------
Class
    Foam::powerLawSlipFvPatchVectorField

Group
    grpWallBoundaryConditions

Description
    Mold wall with hydrodynamic power-law friction on the SMC (docs/model.md
    1.3 and 4; foamsmc/materials/friction.py):

        traction on the SMC = -lambda (|u_s|/v0)^(m-1) u_s,

    u_s the tangential slip velocity relative to the mold. In the finite-volume
    discretisation the wall shear stress is (eta/delta)(u_c - u_s), eta the
    face viscosity the momentum Laplacian uses and delta = 1/deltaCoeffs, so
    the slip speed of a face solves (friction.py:wall_slip_speed)

        lambda v0^(1-m) u_s^m + (eta/delta) u_s = (eta/delta) u_c,

    u_c the tangential speed of the wall cell relative to the mold. The left
    side is monotone in u_s: one root in [0, u_c], found by Newton per face.
    As in friction.py, |u_s| in the power is floored at slipFloor*v0 (default
    1e-3 v0): below the floor the law is linear, so it stays finite in slope.

    The law acts on the SMC fraction alpha_f of a face, the air slides freely:

        u_t = alpha_f u_s + (1 - alpha_f) u_c,t    (relative to the mold)

    and the normal component is the mold velocity: 0 (moving false) or the
    registered uniformDimensionedScalarField moldSpeed times the mold's
    direction of motion (default (0 0 1)), of which the face takes the normal
    part (moving true). Written as

        U_b = U_mold + f (I - n n).(U_c - U_mold),
        f   = alpha_f u_s/u_c + (1 - alpha_f),

    a partialSlip-like condition whose slip factor f is updated from the cell
    values at every evaluation (implicit in the momentum matrix through the
    diagonal, as partialSlip). eta is the patch value of the registered
    volScalarField named by the entry mu (default mu): smcFoam registers the
    mixture viscosity mu = rho nu it uses in fvm::laplacian(mu, U), whose face
    value on a boundary is the patch value.

Usage
    \table
        Property     | Description                          | Required | Default
        alpha        | SMC phase-fraction field             | no  | alpha.smc
        lambda       | friction coefficient [Pa s/m]        | yes |
        m            | friction exponent [-]                | yes |
        v0           | reference slip speed [m/s]           | yes |
        moving       | normal velocity from moldSpeed       | no  | false
        direction    | direction of the mold motion         | no  | (0 0 1)
        mu           | dynamic viscosity field              | no  | mu
        stress       | further stress field on the wall     | no  | fiberStress
        slipFloor    | floor of |u_s| relative to v0        | no  | 1e-3
        slipFactor   | the last evaluation's f (restart)    | no  | 1
    \endtable

    \verbatim
    topMold
    {
        type    powerLawSlip;
        alpha   alpha.smc;
        lambda  3e6;
        m       0.6;
        v0      0.001;
        moving  true;
        value   uniform (0 0 0);
    }
    \endverbatim

    The friction balances the SMC's whole traction on the mold: the
    viscous one and that of the volSymmTensorField named by stress (default
    fiberStress, smcFoam's anisotropic fiber stress; ignored if absent),
    whose tangential traction (sigma.n)_t enters as a secant viscosity of
    the face's shear, eta -> eta + (sigma.n).g/|g|^2 with g the tangential
    snGrad, exact once the outer iterations have converged.

    lambda 0 gives a free-slip wall (moving with the mold in the normal
    direction).

SourceFiles
    powerLawSlipFvPatchVectorField.C

\*---------------------------------------------------------------------------*/

#ifndef powerLawSlipFvPatchVectorField_H
#define powerLawSlipFvPatchVectorField_H

#include "transformFvPatchFields.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

/*---------------------------------------------------------------------------*\
                 Class powerLawSlipFvPatchVectorField Declaration
\*---------------------------------------------------------------------------*/

class powerLawSlipFvPatchVectorField
:
    public transformFvPatchVectorField
{
    // Private data

        //- Name of the SMC phase fraction
        word alphaName_;

        //- Name of the dynamic viscosity field
        word muName_;

        //- Name of the stress field besides the viscous one whose wall
        //  traction the friction balances (the fiber stress)
        word stressName_;

        //- Friction coefficient lambda [Pa s/m]
        scalar lambda_;

        //- Friction exponent m [-]
        scalar m_;

        //- Reference slip speed v0 [m/s]
        scalar v0_;

        //- Floor of |u_s| relative to v0
        scalar slipFloor_;

        //- Normal velocity from the registered moldSpeed
        bool moving_;

        //- Direction of the mold motion (unit)
        vector direction_;

        //- Slip factor f per face (1: free slip, 0: no slip)
        scalarField slipFactor_;

        //- Mold velocity of the current evaluation
        vector Umold_;


    // Private Member Functions

        //- Slip speed u_s of a face from u_c and a = eta/delta (Newton)
        scalar slipSpeed(const scalar uc, const scalar a) const;

        //- Effective coefficient lambda (max(u, floor)/v0)^(m-1)
        inline scalar lambdaEff(const scalar u) const;

        //- The registered field of a given type and name, or a clear error
        template<class FieldType>
        const FieldType& lookupField(const word& fieldName) const;

        //- Read and check the coefficients
        void checkCoeffs() const;


public:

    //- Runtime type information
    TypeName("powerLawSlip");


    // Constructors

        //- Construct from patch and internal field
        powerLawSlipFvPatchVectorField
        (
            const fvPatch&,
            const DimensionedField<vector, volMesh>&
        );

        //- Construct from patch, internal field and dictionary
        powerLawSlipFvPatchVectorField
        (
            const fvPatch&,
            const DimensionedField<vector, volMesh>&,
            const dictionary&
        );

        //- Construct by mapping onto a new patch
        powerLawSlipFvPatchVectorField
        (
            const powerLawSlipFvPatchVectorField&,
            const fvPatch&,
            const DimensionedField<vector, volMesh>&,
            const fvPatchFieldMapper&
        );

        //- Construct as copy
        powerLawSlipFvPatchVectorField
        (
            const powerLawSlipFvPatchVectorField&
        );

        //- Construct and return a clone
        virtual tmp<fvPatchVectorField> clone() const
        {
            return tmp<fvPatchVectorField>
            (
                new powerLawSlipFvPatchVectorField(*this)
            );
        }

        //- Construct as copy setting internal field reference
        powerLawSlipFvPatchVectorField
        (
            const powerLawSlipFvPatchVectorField&,
            const DimensionedField<vector, volMesh>&
        );

        //- Construct and return a clone setting internal field reference
        virtual tmp<fvPatchVectorField> clone
        (
            const DimensionedField<vector, volMesh>& iF
        ) const
        {
            return tmp<fvPatchVectorField>
            (
                new powerLawSlipFvPatchVectorField(*this, iF)
            );
        }


    // Member Functions

        // Attributes

            //- The value is not assignable
            virtual bool assignable() const
            {
                return false;
            }


        // Access

            //- Slip factor f per face of the last evaluation
            const scalarField& slipFactor() const
            {
                return slipFactor_;
            }


        // Mapping

            //- Map (and resize as needed) from self given a mapping object
            virtual void autoMap(const fvPatchFieldMapper&);

            //- Reverse map the given fvPatchField onto this fvPatchField
            virtual void rmap(const fvPatchVectorField&, const labelList&);


        // Evaluation

            //- Update the slip factor from the cell values (Newton per face)
            virtual void updateCoeffs();

            //- Return gradient at boundary
            virtual tmp<vectorField> snGrad() const;

            //- Evaluate the patch field
            virtual void evaluate
            (
                const Pstream::commsTypes commsType =
                    Pstream::commsTypes::blocking
            );

            //- Return face-gradient transform diagonal
            virtual tmp<vectorField> snGradTransformDiag() const;


        //- Write
        virtual void write(Ostream&) const;
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
