// Compression force on a mold patch, scaled to the tool width:
// widthScale sum_faces ((p I - tau - sigmaF).Sf).e_z, tau = 2 mu D',
// D' = dev(symm(grad(U))) (the SMC compacts),
// sigmaF the fiber stress, > 0 when the charge pushes the top mold up.

namespace Foam
{

inline scalar moldForce
(
    const volScalarField& p,
    const volScalarField& mu,
    const volTensorField& gradU,
    const volSymmTensorField& sigmaF,
    const label patchi,
    const scalar widthScale
)
{
    const vectorField& Sf = p.mesh().Sf().boundaryField()[patchi];
    const symmTensorField tau
    (
        2*mu.boundaryField()[patchi]*dev(symm(gradU.boundaryField()[patchi]))
      + sigmaF.boundaryField()[patchi]
    );
    const vectorField force(p.boundaryField()[patchi]*Sf - (tau & Sf));

    return widthScale*gSum(force.component(vector::Z)());
}

} // End namespace Foam
