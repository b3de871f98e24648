/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
\*---------------------------------------------------------------------------*/

#include "compactionEOS.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
    defineTypeNameAndDebug(compactionEOS, 0);
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::compactionEOS::compactionEOS(const objectRegistry& obr)
:
    IOdictionary
    (
        IOobject
        (
            "compactionProperties",
            obr.time().constant(),
            obr,
            IOobject::MUST_READ,
            IOobject::NO_WRITE
        )
    ),
    rho0_(get<scalar>("rho0")),
    tensionModulus_(lookupOrDefault<scalar>("tensionModulus", 0)),
    incompressible_(lookupOrDefault<bool>("incompressible", false))
{
    if (incompressible_)
    {
        if (rho0_ <= 0)
        {
            FatalIOErrorInFunction(*this)
                << "compactionProperties: expected rho0 > 0" << exit(FatalIOError);
        }
        Info<< "Compaction EOS: none, the SMC is incompressible" << endl;
        return;
    }

    const List<Tuple2<scalar, scalar>> table
    (
        get<List<Tuple2<scalar, scalar>>>("table")
    );

    // The same checks as foamsmc/materials/compaction.py (check_table)
    if (table.size() < 2 || rho0_ <= 0 || tensionModulus_ < 0)
    {
        FatalIOErrorInFunction(*this)
            << "compactionProperties: expected rho0 > 0, tensionModulus >= 0"
            << " and a table of at least two (p E) pairs"
            << exit(FatalIOError);
    }
    p_.setSize(table.size());
    E_.setSize(table.size());
    forAll(table, i)
    {
        p_[i] = table[i].first();
        E_[i] = table[i].second();
        if
        (
            E_[i] > 0
         || (i > 0 && (p_[i] <= p_[i-1] || E_[i] >= E_[i-1]))
        )
        {
            FatalIOErrorInFunction(*this)
                << "compactionProperties: table pair " << i << " " << table[i]
                << ": expected pressures increasing and strains E <= 0"
                << " decreasing" << exit(FatalIOError);
        }
    }
    if (p_[0] != 0 || E_[0] != 0)
    {
        FatalIOErrorInFunction(*this)
            << "compactionProperties: the table starts at (0 0), got "
            << table[0] << exit(FatalIOError);
    }

    Info<< "Compaction EOS: " << p_.size() << " pairs up to p = "
        << p_.last() << " Pa, E = " << E_.last() << " (rho/rho0 = "
        << Foam::exp(-E_.last()) << ")" << endl;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::label Foam::compactionEOS::segment(const scalar p) const
{
    // the table segment [i-1, i] holding p > 0: the last one beyond it
    label i = 1;
    while (i < p_.size() - 1 && p > p_[i])
    {
        ++i;
    }
    return i;
}


Foam::scalar Foam::compactionEOS::strain(const scalar p) const
{
    if (incompressible_)
    {
        return 0;
    }
    if (p <= 0)
    {
        return tensionModulus_ > 0 ? -p/tensionModulus_ : 0;
    }

    const label i = segment(p);
    return E_[i-1] + (E_[i] - E_[i-1])*(p - p_[i-1])/(p_[i] - p_[i-1]);
}


Foam::scalar Foam::compactionEOS::dStrainDp(const scalar p) const
{
    if (incompressible_)
    {
        return 0;
    }
    if (p <= 0)
    {
        return tensionModulus_ > 0 ? -1/tensionModulus_ : 0;
    }

    const label i = segment(p);
    return (E_[i] - E_[i-1])/(p_[i] - p_[i-1]);
}


void Foam::compactionEOS::checkRange
(
    const volScalarField& p,
    const label celli,
    const scalar E
) const
{
    // A strain |E| > 50 (the card's curve spans |E| < 0.5; exp overflows
    // beyond 709) is no compaction but diverged outer iterations, which may
    // pass through large strains and recover: stop only here, with the
    // cause instead of a floating point exception.
    const scalar pi = p[celli];
    if (std::isfinite(pi) && mag(E) <= 50)
    {
        return;
    }
    FatalErrorInFunction
        << "the SMC's EOS pressure " << pi << " Pa (" << pi/1e5 << " bar) in cell "
        << celli << " at " << p.mesh().C()[celli] << " m, t = "
        << p.time().timeName() << " s, is outside the compaction EOS: "
        << (pi < 0 ? "the SMC in tension" : "compacted beyond any density")
        << ". The pressure-velocity iterations diverged there (try a smaller "
        << "maxDeltaT or more outer correctors; the log above shows the "
        << "residuals and the press's last trials)" << exit(FatalError);
}


void Foam::compactionEOS::correct
(
    const volScalarField& p,
    volScalarField& rho,
    volScalarField& psi
) const
{
    // psi is the pressure equation's linearisation: in the no-tension
    // branch (p <= 0, tensionModulus 0, where the EOS itself has psi = 0)
    // that of the first segment, so that the iterations see the kink at
    // p = 0 from both sides (with psi = 0 there they drive the SMC into
    // tension where a squeeze needs a small positive pressure). At
    // convergence rho is the EOS's on either side.
    const scalar pKink =
        tensionModulus_ > 0 || incompressible_ ? -GREAT : 0.5*p_[1];
    forAll(p, celli)
    {
        const scalar E = strain(p[celli]);
        checkRange(p, celli, E);
        rho[celli] = rho0_*Foam::exp(-E);
        psi[celli] = this->psi(max(p[celli], pKink));
    }

    volScalarField::Boundary& rhob = rho.boundaryFieldRef();
    volScalarField::Boundary& psib = psi.boundaryFieldRef();
    forAll(rhob, patchi)
    {
        const fvPatchScalarField& pp = p.boundaryField()[patchi];
        forAll(pp, facei)
        {
            rhob[patchi][facei] = this->rho(pp[facei]);
            psib[patchi][facei] = this->psi(max(pp[facei], pKink));
        }
    }
}


// ************************************************************************* //
