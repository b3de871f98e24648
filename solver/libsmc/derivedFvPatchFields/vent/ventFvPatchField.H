/*---------------------------------------------------------------------------*\
  =========                 |
  \\      /  F ield         | OpenFOAM: The Open Source CFD Toolbox
   \\    /   O peration     |
    \\  /    A nd           | www.openfoam.com
     \\/     M anipulation  |
-------------------------------------------------------------------------------
    Copyright (C) 2011-2016 OpenFOAM Foundation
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

Class
    Foam::ventFvPatchField

Group
    grpOutletBoundaryConditions

Description
    A mold vent: open for the air, closed for the SMC. A mixed condition
    whose fixed-value fraction is the closure c = min(alpha_f/alphaClosed, 1)
    of the face, alpha_f the larger SMC fraction of the face and its cell
    (fixedIn smc: the velocity, fixed to refValue = 0 where the paste reaches
    the vent, zero gradient where air leaves), or 1 - c (fixedIn air: the
    pressure, fixed to refValue where air leaves, zero gradient, i.e. no flux
    driven by it, where the paste sits). With alpha fixed to 0 at the vent
    (the air's only, in and out: no paste leaves), alpha_f is the cell's, and
    alphaClosed (default 0.5) shuts a face once its cell is half paste: air
    left under the top mold while the paste reached the vent's lower cells
    escapes (a face shut by the smeared front's traces of paste traps it,
    and the front never reaches the tool's end).
    The pair keeps the SMC in the mold once it fills it (the real vents of
    a mold are too narrow for the paste): with incompressible SMC the press
    force then rises to its maximum and the controller stops the mold.

Usage
    \table
        Property     | Description                      | Required | Default
        alpha        | SMC phase-fraction field         | no  | alpha.smc
        fixedIn      | smc or air                       | yes |
        alphaClosed  | alpha_f from which a face is shut | no  | 0.5
        refValue     | value where fixed, uniform       | yes |
    \endtable

    \verbatim
    vent    // in 0/U
    {
        type        vent;
        fixedIn     smc;
        refValue    uniform (0 0 0);
        value       uniform (0 0 0);
    }
    vent    // in 0/p_rgh
    {
        type        vent;
        fixedIn     air;
        refValue    uniform 0;
        value       uniform 0;
    }
    \endverbatim

SeeAlso
    Foam::inletOutletFvPatchField

SourceFiles
    ventFvPatchField.C

\*---------------------------------------------------------------------------*/

#ifndef ventFvPatchField_H
#define ventFvPatchField_H

#include "mixedFvPatchField.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

/*---------------------------------------------------------------------------*\
                   Class ventFvPatchField Declaration
\*---------------------------------------------------------------------------*/

template<class Type>
class ventFvPatchField
:
    public mixedFvPatchField<Type>
{

protected:

    // Protected data

        //- Name of the SMC phase fraction
        word alphaName_;

        //- Fixed where the face is SMC (true) or air (false)
        bool fixedInSmc_;

        //- SMC fraction from which a face is closed
        scalar alphaClosed_;

        //- The value where the vent is fixed, uniform over the patch: the
        //  refValue of every decomposed or reconstructed piece (a piece
        //  without faces has no refValue list to map from), written as such
        Type fixedValue_;


public:

    //- Runtime type information
    TypeName("vent");


    // Constructors

        //- Construct from patch and internal field
        ventFvPatchField
        (
            const fvPatch&,
            const DimensionedField<Type, volMesh>&
        );

        //- Construct from patch, internal field and dictionary
        ventFvPatchField
        (
            const fvPatch&,
            const DimensionedField<Type, volMesh>&,
            const dictionary&
        );

        //- Construct by mapping given ventFvPatchField onto a new patch
        ventFvPatchField
        (
            const ventFvPatchField<Type>&,
            const fvPatch&,
            const DimensionedField<Type, volMesh>&,
            const fvPatchFieldMapper&
        );

        //- Construct as copy
        ventFvPatchField
        (
            const ventFvPatchField<Type>&
        );

        //- Construct and return a clone
        virtual tmp<fvPatchField<Type>> clone() const
        {
            return tmp<fvPatchField<Type>>
            (
                new ventFvPatchField<Type>(*this)
            );
        }

        //- Construct as copy setting internal field reference
        ventFvPatchField
        (
            const ventFvPatchField<Type>&,
            const DimensionedField<Type, volMesh>&
        );

        //- Construct and return a clone setting internal field reference
        virtual tmp<fvPatchField<Type>> clone
        (
            const DimensionedField<Type, volMesh>& iF
        ) const
        {
            return tmp<fvPatchField<Type>>
            (
                new ventFvPatchField<Type>(*this, iF)
            );
        }


    // Member functions

        // Attributes

            //- Return true: this patch field is altered by assignment
            virtual bool assignable() const
            {
                return true;
            }


        //- Update the coefficients associated with the patch field
        virtual void updateCoeffs();

        //- Write
        virtual void write(Ostream&) const;


    // Member operators

        virtual void operator=(const fvPatchField<Type>& pvf);
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#ifdef NoRepository
    #include "ventFvPatchField.C"
#endif

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
