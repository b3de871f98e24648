/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
\*---------------------------------------------------------------------------*/

#include "fiberOrientation.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
    defineTypeNameAndDebug(fiberOrientation, 0);
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::fiberOrientation::fiberOrientation(const objectRegistry& obr)
:
    IOdictionary
    (
        IOobject
        (
            "orientationProperties",
            obr.time().constant(),
            obr,
            IOobject::MUST_READ,
            IOobject::NO_WRITE
        )
    ),
    closure_(fiberClosures::closureTypeNames.get("closure", *this)),
    xi_(get<scalar>("shapeFactor")),
    CI_(lookupOrDefault<scalar>("interaction", 0)),
    eta2Ratio_(lookupOrDefault<scalar>("eta2Ratio", 0)),
    alphaSmall_(lookupOrDefault<scalar>("alphaSmall", 1e-6)),
    stabilisation_(lookupOrDefault<scalar>("stabilisation", 1)),
    stabilisationIsotropic_
    (
        lookupOrDefault<scalar>("stabilisationIsotropic", 0.1)
    )
{
    if
    (
        mag(xi_) > 1 || CI_ < 0 || eta2Ratio_ < 0 || stabilisation_ < 0
     || stabilisationIsotropic_ < 0 || alphaSmall_ <= 0
    )
    {
        FatalIOErrorInFunction(*this)
            << "orientationProperties: expected |shapeFactor| <= 1,"
            << " interaction >= 0, eta2Ratio >= 0, stabilisation and"
            << " stabilisationIsotropic >= 0 and alphaSmall > 0, got"
            << " shapeFactor " << xi_ << ", interaction " << CI_
            << ", eta2Ratio " << eta2Ratio_ << ", stabilisation "
            << stabilisation_ << ", stabilisationIsotropic "
            << stabilisationIsotropic_ << ", alphaSmall " << alphaSmall_
            << exit(FatalIOError);
    }

    Info<< "Fiber orientation: Jeffery, " << closureName() << " closure, xi "
        << xi_ << ", CI " << CI_ << ", eta2/eta " << eta2Ratio_ << endl;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::tmp<Foam::volSymmTensorField::Internal> Foam::fiberOrientation::rate
(
    const volSymmTensorField& A,
    const volTensorField& gradU
) const
{
    tmp<volSymmTensorField::Internal> tr
    (
        new volSymmTensorField::Internal
        (
            IOobject("orientationRate", A.time().timeName(), A.mesh()),
            A.mesh(),
            dimensionedSymmTensor(A.dimensions()/dimTime, Zero)
        )
    );
    symmTensorField& r = tr.ref().field();

    forAll(r, celli)
    {
        r[celli] = fiberClosures::jefferyRate
        (
            closure_, A[celli], gradU[celli].T(), xi_, CI_
        );
    }

    return tr;
}


void Foam::fiberOrientation::project(volSymmTensorField& A) const
{
    symmTensorField& Ai = A.primitiveFieldRef();
    forAll(Ai, celli)
    {
        Ai[celli] = fiberClosures::projectPhysical(Ai[celli]);
    }
    A.correctBoundaryConditions();
}


Foam::tmp<Foam::volSymmTensorField> Foam::fiberOrientation::anisotropicStress
(
    const volSymmTensorField& A,
    const volTensorField& gradU,
    const volScalarField& mu
) const
{
    tmp<volSymmTensorField> tsigma
    (
        new volSymmTensorField
        (
            IOobject("fiberStress", A.time().timeName(), A.mesh()),
            A.mesh(),
            dimensionedSymmTensor(mu.dimensions()/dimTime, Zero)
        )
    );
    volSymmTensorField& sigma = tsigma.ref();

    if (eta2Ratio_ <= 0)
    {
        return tsigma;
    }

    auto fiberStress = [&](const symmTensor& a, const tensor& g, scalar eta)
    {
        // symm(gradU) = symm(L)
        return eta2Ratio_*eta*fiberClosures::contract(closure_, a, symm(g));
    };

    forAll(sigma, celli)
    {
        sigma[celli] = fiberStress(A[celli], gradU[celli], mu[celli]);
    }

    volSymmTensorField::Boundary& sigmab = sigma.boundaryFieldRef();
    forAll(sigmab, patchi)
    {
        const fvPatchSymmTensorField& Ap = A.boundaryField()[patchi];
        const fvPatchTensorField& gp = gradU.boundaryField()[patchi];
        const fvPatchScalarField& mup = mu.boundaryField()[patchi];
        fvPatchSymmTensorField& sp = sigmab[patchi];
        forAll(sp, facei)
        {
            sp[facei] = fiberStress(Ap[facei], gp[facei], mup[facei]);
        }
    }

    return tsigma;
}


// ************************************************************************* //
