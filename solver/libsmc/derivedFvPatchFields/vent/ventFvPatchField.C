/*---------------------------------------------------------------------------*\
  =========                 |
  \\      /  F ield         | OpenFOAM: The Open Source CFD Toolbox
   \\    /   O peration     |
    \\  /    A nd           | www.openfoam.com
     \\/     M anipulation  |
-------------------------------------------------------------------------------
    Copyright (C) 2011-2017 OpenFOAM Foundation
    Copyright (C) 2017 OpenCFD Ltd.
    Modified for foamsmc (smcFoam): the mold vent, from inletOutlet
-------------------------------------------------------------------------------
License
    This file is part of OpenFOAM.

    OpenFOAM is free software: you can redistribute it and/or modify it
    under the terms of the GNU General Public License as published by
    the Free Software Foundation, either version 3 of the License, or
    (at your option) any later version.

    OpenFOAM is distributed in the hope that it will be useful, but WITHOUT
    ANY WARRANTY; without even the implied warranty of MERCHANTABILITY or
    FITNESS FOR A PARTICULAR PURPOSE.  See the GNU General Public License
    for more details.

    You should have received a copy of the GNU General Public License
    along with OpenFOAM.  If not, see <http://www.gnu.org/licenses/>.

\*---------------------------------------------------------------------------*/

#include "ventFvPatchField.H"

// A face is shut once its cell is half paste (the vent's alpha is the air's)
static const Foam::scalar ventAlphaClosedDefault = 0.5;

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

template<class Type>
Foam::ventFvPatchField<Type>::ventFvPatchField
(
    const fvPatch& p,
    const DimensionedField<Type, volMesh>& iF
)
:
    mixedFvPatchField<Type>(p, iF),
    alphaName_("alpha.smc"),
    fixedInSmc_(true),
    alphaClosed_(ventAlphaClosedDefault),
    fixedValue_(Zero)
{
    this->refValue() = Zero;
    this->refGrad() = Zero;
    this->valueFraction() = 0.0;
}


template<class Type>
Foam::ventFvPatchField<Type>::ventFvPatchField
(
    const ventFvPatchField<Type>& ptf,
    const fvPatch& p,
    const DimensionedField<Type, volMesh>& iF,
    const fvPatchFieldMapper& mapper
)
:
    mixedFvPatchField<Type>(ptf, p, iF, mapper),
    alphaName_(ptf.alphaName_),
    fixedInSmc_(ptf.fixedInSmc_),
    alphaClosed_(ptf.alphaClosed_),
    fixedValue_(ptf.fixedValue_)
{
    this->refValue() = fixedValue_;
}


template<class Type>
Foam::ventFvPatchField<Type>::ventFvPatchField
(
    const fvPatch& p,
    const DimensionedField<Type, volMesh>& iF,
    const dictionary& dict
)
:
    mixedFvPatchField<Type>(p, iF),
    alphaName_(dict.lookupOrDefault<word>("alpha", "alpha.smc")),
    fixedInSmc_(true),
    alphaClosed_(dict.lookupOrDefault<scalar>("alphaClosed", ventAlphaClosedDefault)),
    fixedValue_(Zero)
{
    this->patchType() = dict.lookupOrDefault<word>("patchType", word::null);

    const word fixedIn(dict.get<word>("fixedIn"));
    if (fixedIn != "smc" && fixedIn != "air")
    {
        FatalIOErrorInFunction(dict)
            << "fixedIn " << fixedIn << ": expected smc or air"
            << exit(FatalIOError);
    }
    fixedInSmc_ = (fixedIn == "smc");

    // refValue: uniform (of a nonuniform list, the first value)
    {
        ITstream& is = dict.lookup("refValue");
        const token t(is);
        if (t.isWord() && t.wordToken() == "uniform")
        {
            is >> fixedValue_;
        }
        else
        {
            const Field<Type> f("refValue", dict, p.size());
            if (f.size())
            {
                fixedValue_ = f[0];
            }
        }
    }
    this->refValue() = fixedValue_;

    if (dict.found("value"))
    {
        fvPatchField<Type>::operator=
        (
            Field<Type>("value", dict, p.size())
        );
    }
    else
    {
        fvPatchField<Type>::operator=(this->refValue());
    }

    this->refGrad() = Zero;
    this->valueFraction() = 0.0;
}


template<class Type>
Foam::ventFvPatchField<Type>::ventFvPatchField
(
    const ventFvPatchField<Type>& ptf
)
:
    mixedFvPatchField<Type>(ptf),
    alphaName_(ptf.alphaName_),
    fixedInSmc_(ptf.fixedInSmc_),
    alphaClosed_(ptf.alphaClosed_),
    fixedValue_(ptf.fixedValue_)
{
    this->refValue() = fixedValue_;
}


template<class Type>
Foam::ventFvPatchField<Type>::ventFvPatchField
(
    const ventFvPatchField<Type>& ptf,
    const DimensionedField<Type, volMesh>& iF
)
:
    mixedFvPatchField<Type>(ptf, iF),
    alphaName_(ptf.alphaName_),
    fixedInSmc_(ptf.fixedInSmc_),
    alphaClosed_(ptf.alphaClosed_),
    fixedValue_(ptf.fixedValue_)
{
    this->refValue() = fixedValue_;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

template<class Type>
void Foam::ventFvPatchField<Type>::updateCoeffs()
{
    if (this->updated())
    {
        return;
    }

    // closure of each face: 0 open (air), 1 shut (paste), from the larger
    // SMC fraction of the face and of its cell: the face value of alpha's
    // inletOutlet follows the sign of the flux, and with the paste at a
    // shut vent (flux ~ 0) it would flip between the cell's and the inlet's
    // from one outer iteration to the next (in a full mold's hold: a cycle
    // of period two that never converges)
    const fvPatchScalarField& alphaPatch =
        this->patch().template
            lookupPatchField<volScalarField, scalar>(alphaName_);
    const scalarField alphap
    (
        min
        (
            max
            (
                max(alphaPatch, alphaPatch.patchInternalField())
               /max(alphaClosed_, SMALL),
                scalar(0)
            ),
            scalar(1)
        )
    );

    this->refValue() = fixedValue_;
    if (fixedInSmc_)
    {
        this->valueFraction() = alphap;
    }
    else
    {
        this->valueFraction() = 1 - alphap;
    }

    mixedFvPatchField<Type>::updateCoeffs();
}


template<class Type>
void Foam::ventFvPatchField<Type>::write(Ostream& os) const
{
    fvPatchField<Type>::write(os);
    os.writeEntryIfDifferent<word>("alpha", "alpha.smc", alphaName_);
    os.writeEntry("fixedIn", word(fixedInSmc_ ? "smc" : "air"));
    os.writeEntryIfDifferent<scalar>("alphaClosed", ventAlphaClosedDefault, alphaClosed_);
    os.writeKeyword("refValue")
        << word("uniform") << token::SPACE << fixedValue_
        << token::END_STATEMENT << nl;
    this->writeEntry("value", os);
}


// * * * * * * * * * * * * * * * Member Operators  * * * * * * * * * * * * * //

template<class Type>
void Foam::ventFvPatchField<Type>::operator=
(
    const fvPatchField<Type>& ptf
)
{
    fvPatchField<Type>::operator=
    (
        this->valueFraction()*this->refValue()
        + (1 - this->valueFraction())*ptf
    );
}


// ************************************************************************* //
