/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
\*---------------------------------------------------------------------------*/

#include "powerLawSlipFvPatchVectorField.H"
#include "addToRunTimeSelectionTable.H"
#include "volFields.H"
#include "uniformDimensionedFields.H"

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

inline Foam::scalar Foam::powerLawSlipFvPatchVectorField::lambdaEff
(
    const scalar u
) const
{
    return lambda_*pow(max(u, slipFloor_*v0_)/v0_, m_ - 1);
}


Foam::scalar Foam::powerLawSlipFvPatchVectorField::slipSpeed
(
    const scalar uc,
    const scalar a
) const
{
    // Newton on r(u) = lambdaEff(u) u + a (u - uc), as
    // foamsmc/materials/friction.py:wall_slip_speed (same start, same
    // derivative, same clipping to [0, uc], same tolerance)
    const scalar vFloor = slipFloor_*v0_;
    const scalar tol = 1e-12;
    const label maxIter = 50;

    // Fixed-point start
    scalar us = uc*a/(a + lambdaEff(uc) + VSMALL);

    for (label iter = 0; iter < maxIter; ++iter)
    {
        const scalar le = lambdaEff(us);
        const scalar r = le*us + a*(us - uc);

        // d(lambdaEff u)/du = m lambdaEff above the floor, lambdaEff below it
        const scalar dr = (us > vFloor ? m_ : scalar(1))*le + a;
        const scalar step = r/dr;

        us = min(max(us - step, scalar(0)), uc);

        if (mag(step) <= tol*max(uc, vFloor))
        {
            break;
        }
    }

    return us;
}


template<class FieldType>
const FieldType& Foam::powerLawSlipFvPatchVectorField::lookupField
(
    const word& fieldName
) const
{
    const FieldType* ptr = this->db().template findObject<FieldType>(fieldName);

    if (!ptr)
    {
        FatalErrorInFunction
            << "powerLawSlip on patch " << this->patch().name()
            << " of field " << this->internalField().name()
            << " needs the registered " << FieldType::typeName << ' '
            << fieldName << ", which does not exist." << nl
            << "    The solver (smcFoam) registers mu, moldSpeed and the"
            << " phase fraction; name them with the entries mu and alpha."
            << exit(FatalError);
    }

    return *ptr;
}


void Foam::powerLawSlipFvPatchVectorField::checkCoeffs() const
{
    if (lambda_ < 0 || m_ <= 0 || v0_ <= 0 || slipFloor_ <= 0)
    {
        FatalErrorInFunction
            << "powerLawSlip on patch " << this->patch().name()
            << ": need lambda >= 0, m > 0, v0 > 0 and slipFloor > 0, got"
            << " lambda " << lambda_ << ", m " << m_ << ", v0 " << v0_
            << ", slipFloor " << slipFloor_
            << exit(FatalError);
    }

    if (mag(direction_) < SMALL)
    {
        FatalErrorInFunction
            << "powerLawSlip on patch " << this->patch().name()
            << ": the direction of the mold motion is zero"
            << exit(FatalError);
    }
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::powerLawSlipFvPatchVectorField::powerLawSlipFvPatchVectorField
(
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF
)
:
    transformFvPatchVectorField(p, iF),
    alphaName_("alpha.smc"),
    muName_("mu"),
    stressName_("fiberStress"),
    lambda_(0),
    m_(1),
    v0_(1),
    slipFloor_(1e-3),
    moving_(false),
    direction_(0, 0, 1),
    slipFactor_(p.size(), 1.0),
    Umold_(Zero)
{}


Foam::powerLawSlipFvPatchVectorField::powerLawSlipFvPatchVectorField
(
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF,
    const dictionary& dict
)
:
    transformFvPatchVectorField(p, iF, dict),
    alphaName_(dict.lookupOrDefault<word>("alpha", "alpha.smc")),
    muName_(dict.lookupOrDefault<word>("mu", "mu")),
    stressName_(dict.lookupOrDefault<word>("stress", "fiberStress")),
    lambda_(dict.get<scalar>("lambda")),
    m_(dict.get<scalar>("m")),
    v0_(dict.get<scalar>("v0")),
    slipFloor_(dict.lookupOrDefault<scalar>("slipFloor", 1e-3)),
    moving_(dict.lookupOrDefault<bool>("moving", false)),
    direction_(dict.lookupOrDefault<vector>("direction", vector(0, 0, 1))),
    slipFactor_(p.size(), 1.0),
    Umold_(Zero)
{
    checkCoeffs();

    // The last evaluation's slip factor: the first shear snGrad() gives
    // after a restart is the uninterrupted run's
    if (dict.found("slipFactor"))
    {
        slipFactor_ = scalarField("slipFactor", dict, p.size());
    }
    direction_ /= mag(direction_);

    // Not evaluated here: the fields it needs (mu, moldSpeed) are created by
    // the solver after U is read.
    if (dict.found("value"))
    {
        vectorField::operator=(vectorField("value", dict, p.size()));
    }
    else
    {
        const vectorField n(p.nf());
        const vectorField pif(this->patchInternalField());
        vectorField::operator=(pif - n*(n & pif));
    }
}


Foam::powerLawSlipFvPatchVectorField::powerLawSlipFvPatchVectorField
(
    const powerLawSlipFvPatchVectorField& ptf,
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF,
    const fvPatchFieldMapper& mapper
)
:
    transformFvPatchVectorField(ptf, p, iF, mapper),
    alphaName_(ptf.alphaName_),
    muName_(ptf.muName_),
    stressName_(ptf.stressName_),
    lambda_(ptf.lambda_),
    m_(ptf.m_),
    v0_(ptf.v0_),
    slipFloor_(ptf.slipFloor_),
    moving_(ptf.moving_),
    direction_(ptf.direction_),
    slipFactor_(ptf.slipFactor_, mapper),
    Umold_(ptf.Umold_)
{}


Foam::powerLawSlipFvPatchVectorField::powerLawSlipFvPatchVectorField
(
    const powerLawSlipFvPatchVectorField& ptf
)
:
    transformFvPatchVectorField(ptf),
    alphaName_(ptf.alphaName_),
    muName_(ptf.muName_),
    stressName_(ptf.stressName_),
    lambda_(ptf.lambda_),
    m_(ptf.m_),
    v0_(ptf.v0_),
    slipFloor_(ptf.slipFloor_),
    moving_(ptf.moving_),
    direction_(ptf.direction_),
    slipFactor_(ptf.slipFactor_),
    Umold_(ptf.Umold_)
{}


Foam::powerLawSlipFvPatchVectorField::powerLawSlipFvPatchVectorField
(
    const powerLawSlipFvPatchVectorField& ptf,
    const DimensionedField<vector, volMesh>& iF
)
:
    transformFvPatchVectorField(ptf, iF),
    alphaName_(ptf.alphaName_),
    muName_(ptf.muName_),
    stressName_(ptf.stressName_),
    lambda_(ptf.lambda_),
    m_(ptf.m_),
    v0_(ptf.v0_),
    slipFloor_(ptf.slipFloor_),
    moving_(ptf.moving_),
    direction_(ptf.direction_),
    slipFactor_(ptf.slipFactor_),
    Umold_(ptf.Umold_)
{}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::powerLawSlipFvPatchVectorField::autoMap
(
    const fvPatchFieldMapper& m
)
{
    transformFvPatchVectorField::autoMap(m);
    slipFactor_.autoMap(m);
}


void Foam::powerLawSlipFvPatchVectorField::rmap
(
    const fvPatchVectorField& ptf,
    const labelList& addr
)
{
    transformFvPatchVectorField::rmap(ptf, addr);

    const powerLawSlipFvPatchVectorField& dmptf =
        refCast<const powerLawSlipFvPatchVectorField>(ptf);

    slipFactor_.rmap(dmptf.slipFactor_, addr);
}


void Foam::powerLawSlipFvPatchVectorField::updateCoeffs()
{
    if (updated())
    {
        return;
    }

    const label patchi = this->patch().index();

    const scalarField& alphap =
        lookupField<volScalarField>(alphaName_).boundaryField()[patchi];

    const scalarField& mup =
        lookupField<volScalarField>(muName_).boundaryField()[patchi];

    Umold_ = Zero;
    if (moving_)
    {
        Umold_ =
            lookupField<uniformDimensionedScalarField>("moldSpeed").value()
           *direction_;
    }

    const vectorField n(this->patch().nf());
    const scalarField& deltaCoeffs = this->patch().deltaCoeffs();
    const vectorField Urel(this->patchInternalField() - Umold_);

    const scalar vFloor = slipFloor_*v0_;

    // The friction holds the SMC's whole traction on the mold, viscous and
    // fiber stress: the stress field's tangential traction on the wall
    // (sigma.n) counts as a secant viscosity muF of the face's shear
    // g = snGrad_t, (mu + muF) g = mu g + (sigma.n)_t, exact once the outer
    // iterations converge
    scalarField muF(n.size(), Zero);
    if (this->db().foundObject<volSymmTensorField>(stressName_))
    {
        const symmTensorField& sigmab =
            lookupField<volSymmTensorField>(stressName_).boundaryField()[patchi];
        const vectorField sng(snGrad());
        forAll(muF, facei)
        {
            const vector g(sng[facei] - n[facei]*(n[facei] & sng[facei]));
            const scalar g2 = magSqr(g);

            // no shear beyond round-off (a face at free slip): no viscosity
            const vector Ut(Urel[facei] - n[facei]*(n[facei] & Urel[facei]));
            const scalar gRound = 1e-9*mag(Ut)*deltaCoeffs[facei];
            if (g2 > sqr(gRound) + VSMALL)
            {
                muF[facei] = max((sigmab[facei] & n[facei]) & g, 0)/g2;
            }
        }
    }

    forAll(slipFactor_, facei)
    {
        // SMC slip factor u_s/u_c of the face
        scalar fSmc = 1;

        if (lambda_ > 0)
        {
            const vector Ut(Urel[facei] - n[facei]*(n[facei] & Urel[facei]));
            const scalar uc = mag(Ut);
            // (eta + etaF)/delta
            const scalar a = (mup[facei] + muF[facei])*deltaCoeffs[facei];

            if (uc > vFloor)
            {
                fSmc = slipSpeed(uc, a)/uc;
            }
            else
            {
                // the whole range [0, uc] is below the floor: linear law
                fSmc = a/(a + lambdaEff(vFloor) + VSMALL);
            }
        }

        const scalar alphaf = min(max(alphap[facei], scalar(0)), scalar(1));

        slipFactor_[facei] = alphaf*fSmc + (1 - alphaf);
    }

    transformFvPatchVectorField::updateCoeffs();
}


Foam::tmp<Foam::vectorField>
Foam::powerLawSlipFvPatchVectorField::snGrad() const
{
    const vectorField n(this->patch().nf());
    const vectorField pif(this->patchInternalField());
    const vectorField Urel(pif - Umold_);

    return
    (
        Umold_ + slipFactor_*(Urel - n*(n & Urel)) - pif
    )*this->patch().deltaCoeffs();
}


void Foam::powerLawSlipFvPatchVectorField::evaluate
(
    const Pstream::commsTypes
)
{
    if (!updated())
    {
        updateCoeffs();
    }

    const vectorField n(this->patch().nf());
    const vectorField Urel(this->patchInternalField() - Umold_);

    vectorField::operator=(Umold_ + slipFactor_*(Urel - n*(n & Urel)));

    transformFvPatchVectorField::evaluate();
}


Foam::tmp<Foam::vectorField>
Foam::powerLawSlipFvPatchVectorField::snGradTransformDiag() const
{
    // d(U_b - U_c)/dU_c = -(n n + (1 - f)(I - n n)); its diagonal with the
    // |n_i| approximation of partialSlip (f = 1 - valueFraction there)
    const vectorField nHat(this->patch().nf());
    vectorField diag(nHat.size());

    diag.replace(vector::X, mag(nHat.component(vector::X)));
    diag.replace(vector::Y, mag(nHat.component(vector::Y)));
    diag.replace(vector::Z, mag(nHat.component(vector::Z)));

    return (1 - slipFactor_)*vector::one + slipFactor_*diag;
}


void Foam::powerLawSlipFvPatchVectorField::write(Ostream& os) const
{
    fvPatchVectorField::write(os);
    os.writeEntry("alpha", alphaName_);
    os.writeEntryIfDifferent<word>("mu", "mu", muName_);
    os.writeEntryIfDifferent<word>("stress", "fiberStress", stressName_);
    os.writeEntry("lambda", lambda_);
    os.writeEntry("m", m_);
    os.writeEntry("v0", v0_);
    os.writeEntryIfDifferent<scalar>("slipFloor", 1e-3, slipFloor_);
    os.writeEntry("moving", moving_);
    os.writeEntryIfDifferent<vector>("direction", vector(0, 0, 1), direction_);
    slipFactor_.writeEntry("slipFactor", os);
    writeEntry("value", os);
}


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
    makePatchTypeField
    (
        fvPatchVectorField,
        powerLawSlipFvPatchVectorField
    );
}

// ************************************************************************* //
