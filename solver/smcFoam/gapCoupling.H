// Coupling of each cell with its neighbours across the gap in a momentum
// matrix: lduMatrix::H1 (minus the sum of the off-diagonal coefficients of
// the cell's row) over the faces weighted by (n.e_z)^2, the faces normal to
// the gap. Those coefficients resist the flow's variation across the gap
// but not its plug modes (uniform in z), which carry the flow front and the
// compaction: pEqn.H (SIMPLEC across the gap) and UEqn.H (U's relaxation)
// leave them out. Per cell, not per unit volume. alongGapCoupling: the
// same over the other faces (pEqn.H counts the bundles' stabilisation there).

namespace Foam
{

inline tmp<scalarField> faceCoupling
(
    const fvVectorMatrix& M,
    const bool acrossGap
)
{
    const fvMesh& mesh = M.psi().mesh();
    tmp<scalarField> tH1(new scalarField(mesh.nCells(), Zero));
    scalarField& H1 = tH1.ref();

    // the owner's row holds upper, the neighbour's lower
    const labelUList& own = mesh.owner();
    const labelUList& nei = mesh.neighbour();
    const scalarField& upper = M.upper();
    const scalarField& lower = M.hasLower() ? M.lower() : M.upper();
    const vectorField& Sf = mesh.Sf().primitiveField();
    const scalarField& magSf = mesh.magSf().primitiveField();

    forAll(own, facei)
    {
        const scalar across = sqr(Sf[facei].z()/magSf[facei]);
        const scalar w = acrossGap ? across : 1 - across;
        H1[own[facei]] -= w*upper[facei];
        H1[nei[facei]] -= w*lower[facei];
    }
    return tH1;
}


inline tmp<scalarField> gapCoupling(const fvVectorMatrix& M)
{
    return faceCoupling(M, true);
}


//- The same over the faces along the gap (weights 1 - (n.e_z)^2)
inline tmp<scalarField> alongGapCoupling(const fvVectorMatrix& M)
{
    return faceCoupling(M, false);
}

} // End namespace Foam
