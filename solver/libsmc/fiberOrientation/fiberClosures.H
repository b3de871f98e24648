/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
-------------------------------------------------------------------------------
Namespace
    Foam::fiberClosures

Description
    Fourth-order closures of the fiber orientation tensor, evaluated as the
    contraction (A4:D)_ij = A4_ijkl D_kl with a symmetric D, which is all the
    orientation equation and the fiber stress need (model.md §1.4;
    foamsmc/orientation/closures.py, the same formulas and coefficients):

        linear    A4 = -3/35 S(I x I) + 6/7 S(I x A)          (Hand 1962)
        quadratic A4 = A x A                                 (Doi 1981)
        hybrid    A4 = (1 - f) linear + f quadratic, f = 1 - 27 det A
                                                  (Advani & Tucker 1987)
        ibof      A4 = b1 S(I x I) + b2 S(I x A) + b3 S(A x A)
                     + b4 S(I x A2) + b5 S(A x A2) + b6 S(A2 x A2)
                  (Chung & Kwon, J. Rheol. 46 (2002) 169, fifth-order fit)

    S is the full symmetrisation; for symmetric B, C:

        S(B x C):D = (B (C:D) + C (B:D) + 2 (B.D.C + C.D.B))/6.

    The IBOF coefficients beta_3, beta_4, beta_6 are the fitted polynomials in
    II = (tr(A)^2 - tr(A.A))/2 and III = det A; beta_1, beta_2, beta_5 follow
    from the exact contraction A4_ijkk = A_ij.

SourceFiles
    fiberClosures.C

\*---------------------------------------------------------------------------*/

#ifndef fiberClosures_H
#define fiberClosures_H

#include "symmTensor.H"
#include "tensor.H"
#include "FixedList.H"
#include "Enum.H"

namespace Foam
{
namespace fiberClosures
{

enum class closureType
{
    linear,
    quadratic,
    hybrid,
    ibof
};

extern const Enum<closureType> closureTypeNames;

//- S(B x C):D for symmetric B, C, D
inline symmTensor symOuterContract
(
    const symmTensor& B,
    const symmTensor& C,
    const symmTensor& D
)
{
    return (B*(C && D) + C*(B && D) + 2*twoSymm(B & D & C))/6;
}

//- The IBOF coefficients beta_1 .. beta_6 of A (tr A = 1)
FixedList<scalar, 6> ibofBetas(const symmTensor& A);

//- A4:D of the closure
symmTensor contract
(
    const closureType closure,
    const symmTensor& A,
    const symmTensor& D
);

//- Material rate of Jeffery's equation with the Folgar-Tucker term,
//  L_ij = dv_i/dx_j (the transpose of OpenFOAM's fvc::grad(U)):
//  DA/Dt = W.A - A.W + xi (D.A + A.D - 2 A4:D) + 2 CI gammaDot (I - 3A),
//  gammaDot = sqrt(2 D:D) (foamsmc/orientation/jeffery.py:jeffery_rate)
symmTensor jefferyRate
(
    const closureType closure,
    const symmTensor& A,
    const tensor& L,
    const scalar xi,
    const scalar CI
);

//- Eigenvalues of a symmetric A, ascending (closed form)
vector spectrum(const symmTensor& A);

//- Unit eigenvector of A for its simple eigenvalue lambda (zero if lambda
//  is a multiple eigenvalue)
vector eigenDirection(const symmTensor& A, const scalar lambda);

//- The nearest physical orientation tensor by spectrum: negative
//  eigenvalues clipped to 0, eigenvalues rescaled to sum 1; a valid A (no
//  eigenvalue below -1e-8) is returned as A/tr(A)
//  (foamsmc/orientation/jeffery.py:project_physical)
symmTensor projectPhysical(const symmTensor& A);

} // End namespace fiberClosures
} // End namespace Foam

#endif

// ************************************************************************* //
