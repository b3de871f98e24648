// Boundary fluxes from the boundary velocity: the powerLawSlip walls are not
// fixesValue(), so neither fvc::flux nor CorrectPhi sets the mold's flux itself.
{
    surfaceScalarField::Boundary& phibf = phi.boundaryFieldRef();
    forAll(phibf, patchi)
    {
        if (!phibf[patchi].coupled())
        {
            phibf[patchi] =
                U.boundaryField()[patchi]
              & mesh.Sf().boundaryField()[patchi];
        }
    }
}
