/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
\*---------------------------------------------------------------------------*/

#include "crossWLF.H"
#include "addToRunTimeSelectionTable.H"
#include "surfaceFields.H"
#include "fvcGrad.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace viscosityModels
{
    defineTypeNameAndDebug(crossWLF, 0);

    addToRunTimeSelectionTable
    (
        viscosityModel,
        crossWLF,
        dictionary
    );
}
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::viscosityModels::crossWLF::readCoeffs
(
    const dictionary& viscosityProperties
)
{
    crossWLFCoeffs_ = viscosityProperties.optionalSubDict(typeName + "Coeffs");

    crossWLFCoeffs_.readEntry("D1", D1_);
    crossWLFCoeffs_.readEntry("shearRate0", shearRate0_);
    crossWLFCoeffs_.readEntry("n", n_);
    crossWLFCoeffs_.readEntry("Tstar", Tstar_);
    crossWLFCoeffs_.readEntry("alpha1", alpha1_);
    crossWLFCoeffs_.readEntry("alpha2", alpha2_);

    // The density converting eta to nu: the coefficients' own, else the
    // phase's rho (the one incompressibleTwoPhaseMixture uses)
    if (crossWLFCoeffs_.found("rho"))
    {
        crossWLFCoeffs_.readEntry("rho", rho_);
    }
    else
    {
        viscosityProperties.readEntry("rho", rho_);
    }

    TName_ = crossWLFCoeffs_.lookupOrDefault<word>("TName", "T");

    if (shearRate0_.value() <= 0 || rho_.value() <= 0 || alpha2_.value() <= 0)
    {
        FatalIOErrorInFunction(crossWLFCoeffs_)
            << "crossWLF: shearRate0, rho and alpha2 must be positive, got "
            << "shearRate0 " << shearRate0_.value()
            << ", rho " << rho_.value()
            << ", alpha2 " << alpha2_.value()
            << exit(FatalIOError);
    }
}


const Foam::volScalarField& Foam::viscosityModels::crossWLF::T() const
{
    const volScalarField* TPtr =
        U_.db().findObject<volScalarField>(TName_);

    if (!TPtr)
    {
        FatalErrorInFunction
            << "crossWLF viscosity model (" << name_ << ") needs the"
            << " temperature field " << TName_ << " but the registry has"
            << " no volScalarField of that name." << nl
            << "    Read/create " << TName_ << " before the transport model,"
            << " or set TName in " << typeName << "Coeffs." << nl
            << "    Available volScalarFields: "
            << U_.db().sortedNames<volScalarField>()
            << exit(FatalError);
    }

    return *TPtr;
}


Foam::tmp<Foam::volScalarField>
Foam::viscosityModels::crossWLF::deviatoricStrainRate() const
{
    // sqrt(2 D':D'), D' = dev(symm(grad(U))): the compaction rate tr(D) of
    // a compressible SMC does not shear the paste (strainRate() counts it:
    // sqrt(1.5) too high in pure compaction)
    return sqrt(2.0)*mag(dev(symm(fvc::grad(U_))));
}


Foam::tmp<Foam::volScalarField>
Foam::viscosityModels::crossWLF::calcNu() const
{
    const volScalarField dT(T() - Tstar_);

    // WLF shift. alpha2 + T - T* > 0 for every physical temperature
    // (T > T* - alpha2 = 208 K with the UPPH card); the bound only keeps the
    // expression finite for nonsense input.
    const volScalarField eta0
    (
        D1_*exp(-alpha1_*dT/max(alpha2_ + dT, 1e-3*alpha2_))
    );

    return
        eta0
       /(scalar(1) + pow(deviatoricStrainRate()/shearRate0_, scalar(1) - n_))
       /rho_;
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::viscosityModels::crossWLF::crossWLF
(
    const word& name,
    const dictionary& viscosityProperties,
    const volVectorField& U,
    const surfaceScalarField& phi
)
:
    viscosityModel(name, viscosityProperties, U, phi),
    crossWLFCoeffs_
    (
        viscosityProperties.optionalSubDict(typeName + "Coeffs")
    ),
    D1_("D1", dimDynamicViscosity, Zero),
    shearRate0_("shearRate0", dimless/dimTime, Zero),
    n_("n", dimless, Zero),
    Tstar_("Tstar", dimTemperature, Zero),
    alpha1_("alpha1", dimless, Zero),
    alpha2_("alpha2", dimTemperature, Zero),
    rho_("rho", dimDensity, Zero),
    TName_("T"),
    nu_
    (
        IOobject
        (
            name,
            U_.time().timeName(),
            U_.db(),
            IOobject::NO_READ,
            IOobject::AUTO_WRITE
        ),
        U_.mesh(),
        dimensionedScalar(dimViscosity, Zero)
    )
{
    readCoeffs(viscosityProperties);
    nu_ = calcNu();
}


// * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * * //

bool Foam::viscosityModels::crossWLF::read
(
    const dictionary& viscosityProperties
)
{
    viscosityModel::read(viscosityProperties);
    readCoeffs(viscosityProperties);

    return true;
}


// ************************************************************************* //
