/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
\*---------------------------------------------------------------------------*/

#include "moldHeatFluxFvPatchScalarField.H"
#include "addToRunTimeSelectionTable.H"
#include "volFields.H"

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

const Foam::volScalarField&
Foam::moldHeatFluxFvPatchScalarField::lookupField(const word& fieldName) const
{
    const volScalarField* ptr = db().findObject<volScalarField>(fieldName);

    if (!ptr)
    {
        FatalErrorInFunction
            << "moldHeatFlux on patch " << patch().name()
            << " of field " << internalField().name()
            << " needs the registered volScalarField " << fieldName
            << ", which does not exist." << nl
            << "    The solver (smcFoam) registers kappa and the phase"
            << " fraction; name them with the entries kappa and alpha."
            << exit(FatalError);
    }

    return *ptr;
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::moldHeatFluxFvPatchScalarField::moldHeatFluxFvPatchScalarField
(
    const fvPatch& p,
    const DimensionedField<scalar, volMesh>& iF
)
:
    mixedFvPatchScalarField(p, iF),
    alphaName_("alpha.smc"),
    kappaName_("kappa"),
    Tmold_(0),
    conductance_(0)
{
    refValue() = Zero;
    refGrad() = Zero;
    valueFraction() = Zero;
}


Foam::moldHeatFluxFvPatchScalarField::moldHeatFluxFvPatchScalarField
(
    const fvPatch& p,
    const DimensionedField<scalar, volMesh>& iF,
    const dictionary& dict
)
:
    mixedFvPatchScalarField(p, iF),
    alphaName_(dict.lookupOrDefault<word>("alpha", "alpha.smc")),
    kappaName_(dict.lookupOrDefault<word>("kappa", "kappa")),
    Tmold_(dict.get<scalar>("Tmold")),
    conductance_(dict.get<scalar>("conductance"))
{
    if (Tmold_ <= 0 || conductance_ < 0)
    {
        FatalIOErrorInFunction(dict)
            << "moldHeatFlux on patch " << p.name()
            << ": need Tmold > 0 (K) and conductance >= 0, got Tmold "
            << Tmold_ << ", conductance " << conductance_
            << exit(FatalIOError);
    }

    this->patchType() = dict.lookupOrDefault<word>("patchType", word::null);

    refValue() = Tmold_;
    refGrad() = Zero;
    valueFraction() = Zero;

    // Not evaluated here: kappa is created by the solver after T is read
    if (dict.found("value"))
    {
        fvPatchScalarField::operator=(scalarField("value", dict, p.size()));
    }
    else
    {
        fvPatchScalarField::operator=(patchInternalField());
    }
}


Foam::moldHeatFluxFvPatchScalarField::moldHeatFluxFvPatchScalarField
(
    const moldHeatFluxFvPatchScalarField& ptf,
    const fvPatch& p,
    const DimensionedField<scalar, volMesh>& iF,
    const fvPatchFieldMapper& mapper
)
:
    mixedFvPatchScalarField(ptf, p, iF, mapper),
    alphaName_(ptf.alphaName_),
    kappaName_(ptf.kappaName_),
    Tmold_(ptf.Tmold_),
    conductance_(ptf.conductance_)
{}


Foam::moldHeatFluxFvPatchScalarField::moldHeatFluxFvPatchScalarField
(
    const moldHeatFluxFvPatchScalarField& ptf
)
:
    mixedFvPatchScalarField(ptf),
    alphaName_(ptf.alphaName_),
    kappaName_(ptf.kappaName_),
    Tmold_(ptf.Tmold_),
    conductance_(ptf.conductance_)
{}


Foam::moldHeatFluxFvPatchScalarField::moldHeatFluxFvPatchScalarField
(
    const moldHeatFluxFvPatchScalarField& ptf,
    const DimensionedField<scalar, volMesh>& iF
)
:
    mixedFvPatchScalarField(ptf, iF),
    alphaName_(ptf.alphaName_),
    kappaName_(ptf.kappaName_),
    Tmold_(ptf.Tmold_),
    conductance_(ptf.conductance_)
{}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::moldHeatFluxFvPatchScalarField::updateCoeffs()
{
    if (updated())
    {
        return;
    }

    const label patchi = patch().index();

    const scalarField alphaf
    (
        min(max(lookupField(alphaName_).boundaryField()[patchi], scalar(0)), scalar(1))
    );
    const scalarField& kappap = lookupField(kappaName_).boundaryField()[patchi];

    const scalarField hGap(alphaf*conductance_);

    valueFraction() = hGap/(hGap + kappap*patch().deltaCoeffs() + VSMALL);
    refValue() = Tmold_;
    refGrad() = Zero;

    mixedFvPatchScalarField::updateCoeffs();
}


void Foam::moldHeatFluxFvPatchScalarField::write(Ostream& os) const
{
    fvPatchScalarField::write(os);
    os.writeEntry("alpha", alphaName_);
    os.writeEntry("Tmold", Tmold_);
    os.writeEntry("conductance", conductance_);
    os.writeEntry("kappa", kappaName_);
    writeEntry("value", os);
}


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
    makePatchTypeField
    (
        fvPatchScalarField,
        moldHeatFluxFvPatchScalarField
    );
}

// ************************************************************************* //
