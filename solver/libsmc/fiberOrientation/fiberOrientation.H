/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
-------------------------------------------------------------------------------
Class
    Foam::fiberOrientation

Description
    The fiber orientation model of the SMC (model.md §1.4), read from
    constant/orientationProperties: the second-order orientation tensor A
    follows Jeffery's equation with the optional Folgar-Tucker term,

        DA/Dt = W.A - A.W + xi (D.A + A.D - 2 A4:D) + 2 CI gammaDot (I - 3A),

    A4 from a closure (fiberClosures.H), and the fibers add the stress

        sigma_f = eta2 (A4:D - (A:D)/3 I),   eta2 = eta2Ratio eta,

    to the paste's (the form model.md §1.4 fixes for every solver).
    With eta2/eta ~ 2500 the explicit fiber stress needs stabilising in the
    momentum equation: both-sides diffusion with the tensor diffusivity
    eta_s = stabilisation eta2 (A + stabilisationIsotropic I)
    (fvm::laplacian(eta_s, U) - fvc::laplacian(eta_s, U), zero once the
    outer iterations converged).
    smcFoam carries A with the SMC (AEqn.H); after each solve A is projected
    onto symmetric, positive semi-definite tensors of unit trace
    (fiberClosures::projectPhysical).

Usage
    constant/orientationProperties:
    \verbatim
    closure         ibof;       // linear | quadratic | hybrid | ibof
    shapeFactor     1;          // xi
    interaction     0;          // CI (0: plain Jeffery)
    eta2Ratio       2490;       // eta2/eta (Shaqfeh-Fredrickson); 0: none
    stabilisation   1;          // optional: both-sides diffusion, eta_s =
    stabilisationIsotropic 0.1; // stabilisation eta2 (A + this I)
    alphaSmall      1e-6;       // optional: the SMC fraction floor of AEqn.H
    \endverbatim

SourceFiles
    fiberOrientation.C

\*---------------------------------------------------------------------------*/

#ifndef fiberOrientation_H
#define fiberOrientation_H

#include "IOdictionary.H"
#include "volFields.H"
#include "fiberClosures.H"

namespace Foam
{

/*---------------------------------------------------------------------------*\
                      Class fiberOrientation Declaration
\*---------------------------------------------------------------------------*/

class fiberOrientation
:
    public IOdictionary
{
    // Private data

        fiberClosures::closureType closure_;
        scalar xi_;
        scalar CI_;
        scalar eta2Ratio_;
        scalar alphaSmall_;
        scalar stabilisation_;
        scalar stabilisationIsotropic_;


public:

    TypeName("fiberOrientation");


    // Constructors

        //- Read constant/orientationProperties
        explicit fiberOrientation(const objectRegistry& obr);


    //- Destructor
    virtual ~fiberOrientation() = default;


    // Member Functions

        fiberClosures::closureType closure() const { return closure_; }
        const word& closureName() const
        {
            return fiberClosures::closureTypeNames[closure_];
        }
        scalar shapeFactor() const { return xi_; }
        scalar interaction() const { return CI_; }
        scalar eta2Ratio() const { return eta2Ratio_; }
        scalar alphaSmall() const { return alphaSmall_; }
        scalar stabilisation() const { return stabilisation_; }
        scalar stabilisationIsotropic() const
        {
            return stabilisationIsotropic_;
        }
        bool fiberStress() const { return eta2Ratio_ > 0; }

        //- DA/Dt in every cell, from OpenFOAM's gradU = fvc::grad(U),
        //  (gradU)_ij = dU_j/dx_i
        tmp<volSymmTensorField::Internal> rate
        (
            const volSymmTensorField& A,
            const volTensorField& gradU
        ) const;

        //- Project every cell onto a physical orientation tensor
        void project(volSymmTensorField& A) const;

        //- The fiber stress without its isotropic part, eta2 A4:D with
        //  eta2 = eta2Ratio mu, in the cells and on the boundary faces
        //  (smcFoam's incompressible pressure carries -eta2 (A:D)/3 I)
        tmp<volSymmTensorField> anisotropicStress
        (
            const volSymmTensorField& A,
            const volTensorField& gradU,
            const volScalarField& mu
        ) const;
};


} // End namespace Foam

#endif

// ************************************************************************* //
