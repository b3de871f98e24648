// Viscosity on the boundary faces: by default that of the wall cell
// (wallViscosity cell), not the one of the face temperature. At a hot
// mold the face temperature (moldHeatFlux) lies well above the first
// cell's, and its viscosity, far below the cell's, makes a skin thinner
// than the cell, on which the outer iterations diverge. The same mu
// enters fvm::laplacian(mu, U), powerLawSlip (eta/delta) and the press
// force. wallViscosity face keeps the face values.
if (wallViscosityFromCell)
{
    for (volScalarField* f : {&mu, &muSmc})
    {
        volScalarField::Boundary& bf = f->boundaryFieldRef();
        forAll(bf, patchi)
        {
            if (!bf[patchi].coupled())
            {
                bf[patchi] == bf[patchi].patchInternalField();
            }
        }
    }
}
