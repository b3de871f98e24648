// smcFoam fields. Order matters: the boundary conditions and the viscosity
// model look up moldSpeed, T, mu and kappa from the registry.

#include "createSmcControls.H"
#include "createRDeltaT.H"

if (LTS)
{
    FatalErrorInFunction
        << "smcFoam does not support local time stepping (localEuler):"
        << " the press is a transient process with a moving mold."
        << exit(FatalError);
}

// Closing speed of the top mold, read by powerLawSlip (moving true)
uniformDimensionedScalarField moldSpeed
(
    IOobject
    (
        "moldSpeed",
        runTime.timeName(),
        mesh,
        IOobject::NO_READ,
        IOobject::NO_WRITE
    ),
    dimensionedScalar(dimVelocity, Zero)
);

Info<< "Reading field p_rgh\n" << endl;
volScalarField p_rgh
(
    IOobject
    (
        "p_rgh",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

Info<< "Reading field U\n" << endl;
volVectorField U
(
    IOobject
    (
        "U",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

#include "createPhi.H"

// Read before the mixture: the crossWLF viscosity of the SMC needs it
Info<< "Reading field T\n" << endl;
volScalarField T
(
    IOobject
    (
        "T",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);


Info<< "Reading transportProperties\n" << endl;
immiscibleIncompressibleTwoPhaseMixture mixture(U, phi);

volScalarField& alpha1(mixture.alpha1());
volScalarField& alpha2(mixture.alpha2());

// The phase fraction on the boundary from the cells (0/alpha.smc carries the
// air's 0 at the vent, while a charge that fills the mold closes it)
alpha1.correctBoundaryConditions();
alpha2 = 1.0 - alpha1;

// The SMC's density at rest (transportProperties) and the air's
const dimensionedScalar& rho10 = mixture.rho1();
const dimensionedScalar& rho20 = mixture.rho2();

if (mag(rho10.value() - rho20.value()) < SMALL*rho10.value())
{
    FatalErrorInFunction
        << "The two phases must differ in density (the SMC flux is"
        << " recovered from the mass flux)"
        << exit(FatalError);
}

// The air: incompressible (transportProperties airCompressible no, the
// default) or an isothermal ideal gas, rho2 = rho20 (p + pAir)/pAir, p the
// gauge pressure (0 at the vent) and pAir the ambient pressure at which it
// has rho20 (airPressure, default 1e5 Pa): air the paste closes in (at the
// vent, behind a folding front) is then squeezed by the press instead of
// keeping its volume, as compressibleInterFoam's second phase (pEqn.H, only
// where closed in: airClosedIn.H)
const bool airCompressible
(
    mixture.lookupOrDefault<bool>("airCompressible", false)
);
const dimensionedScalar pAir
(
    "airPressure",
    dimPressure,
    mixture.lookupOrDefault<scalar>("airPressure", 1e5)
);
if (pAir.value() <= 0)
{
    FatalIOErrorInFunction(mixture)
        << "airPressure " << pAir.value() << ": expected > 0 (Pa)"
        << exit(FatalIOError);
}
const dimensionedScalar psi2("psi2", rho20/pAir);
volScalarField rho2
(
    IOobject
    (
        "rho.air",
        runTime.timeName(),
        mesh,
        IOobject::NO_READ,
        IOobject::NO_WRITE
    ),
    mesh,
    rho20,
    calculatedFvPatchScalarField::typeName
);
rho2.oldTime();

// 1 where the compressible air is closed in by the paste (airClosedIn.H),
// written for ParaView
volScalarField airClosedIn
(
    IOobject
    (
        "airClosedIn",
        runTime.timeName(),
        mesh,
        IOobject::NO_READ,
        airCompressible ? IOobject::AUTO_WRITE : IOobject::NO_WRITE
    ),
    mesh,
    dimensionedScalar(dimless, Zero),
    zeroGradientFvPatchScalarField::typeName
);

// The SMC is compressible: its density follows the compaction EOS
// (constant/compactionProperties) of its pressure.
compactionEOS compaction(mesh);
if (mag(compaction.rho0() - rho10.value()) > 1e-9*rho10.value())
{
    FatalErrorInFunction
        << "compactionProperties rho0 " << compaction.rho0()
        << " differs from the SMC's rho " << rho10.value()
        << " in transportProperties" << exit(FatalError);
}

volScalarField rho1
(
    IOobject
    (
        "rho.smc",
        runTime.timeName(),
        mesh,
        IOobject::READ_IF_PRESENT,
        IOobject::AUTO_WRITE
    ),
    mesh,
    rho10,
    calculatedFvPatchScalarField::typeName
);
rho1.oldTime();

// drho1/dp of the EOS at the last iteration's EOS pressure; written, so that a
// restart's first pressure equation is the uninterrupted run's
volScalarField psi1
(
    IOobject
    (
        "psi.smc",
        runTime.timeName(),
        mesh,
        IOobject::READ_IF_PRESENT,
        IOobject::AUTO_WRITE
    ),
    mesh,
    dimensionedScalar(dimDensity/dimPressure, Zero),
    calculatedFvPatchScalarField::typeName
);

// Rate of the SMC's volume change the phase fraction sees
// (compressibleInterFoam's dgdt: alpha1 alpha2 (D ln rho2/Dt - D ln rho1/Dt))
volScalarField dgdt
(
    IOobject
    (
        "dgdt",
        runTime.timeName(),
        mesh,
        IOobject::READ_IF_PRESENT,
        IOobject::AUTO_WRITE
    ),
    mesh,
    dimensionedScalar(dimless/dimTime, Zero)
);

// Need to store rho for ddt(rho, U)
volScalarField rho
(
    IOobject
    (
        "rho",
        runTime.timeName(),
        mesh,
        IOobject::READ_IF_PRESENT
    ),
    alpha1*rho1 + alpha2*rho2
);
rho.oldTime();

// Mixture dynamic viscosity of the momentum equation, registered as mu:
// powerLawSlip takes its face value (the one fvm::laplacian(mu, U) uses)
volScalarField mu
(
    IOobject
    (
        "mu",
        runTime.timeName(),
        mesh,
        IOobject::READ_IF_PRESENT,
        IOobject::AUTO_WRITE
    ),
    mesh,
    dimensionedScalar(dimDynamicViscosity, Zero)
);
// A restart reads the run's last mu: the mold friction's first evaluation
// of a step (squeezeMesh.H, before the viscosity's update) is then the
// uninterrupted run's. (Assigned, not constructed from mixture.mu(): that
// temporary is also called mu and would take the name in the registry.)
if (!mu.headerOk())
{
    mu = mixture.mu();
}

// The SMC's own viscosity eta (not alpha-weighted): the fiber stress
// eta2 A4:D with eta2 = eta2Ratio eta is weighted once by the SMC fraction
// (UEqn.H), the mixture's mu would weight it twice
volScalarField muSmc
(
    IOobject
    (
        "muSmc",
        runTime.timeName(),
        mesh,
        IOobject::NO_READ,
        IOobject::NO_WRITE
    ),
    rho10*mixture.nuModel1().nu()
);
#include "wallViscosity.H"

// Mass flux
surfaceScalarField rhoPhi
(
    IOobject
    (
        "rhoPhi",
        runTime.timeName(),
        mesh,
        IOobject::NO_READ,
        IOobject::NO_WRITE
    ),
    fvc::interpolate(rho)*phi
);


// Thermal properties of the phases: constant/thermalProperties
Info<< "Reading thermalProperties\n" << endl;
IOdictionary thermalProperties
(
    IOobject
    (
        "thermalProperties",
        runTime.constant(),
        mesh,
        IOobject::MUST_READ_IF_MODIFIED,
        IOobject::NO_WRITE
    )
);

const dimensionSet dimConductivity(dimPower/dimLength/dimTemperature);

const dimensionedScalar Cp1
(
    "Cp", dimSpecificHeatCapacity,
    thermalProperties.subDict(mixture.phase1Name())
);
const dimensionedScalar Cp2
(
    "Cp", dimSpecificHeatCapacity,
    thermalProperties.subDict(mixture.phase2Name())
);
const dimensionedScalar kappa1
(
    "kappa", dimConductivity,
    thermalProperties.subDict(mixture.phase1Name())
);
const dimensionedScalar kappa2
(
    "kappa", dimConductivity,
    thermalProperties.subDict(mixture.phase2Name())
);
const dimensionedScalar rhoCp2("rhoCp2", rho20*Cp2);

// Volumetric heat capacity of the mixture, rho Cp = sum alpha_i rho_i Cp_i
volScalarField rhoCp
(
    IOobject
    (
        "rhoCp",
        runTime.timeName(),
        mesh,
        IOobject::NO_READ,
        IOobject::NO_WRITE
    ),
    min(max(alpha1, scalar(0)), scalar(1))*(rho1*Cp1 - rhoCp2) + rhoCp2
);
rhoCp.oldTime();

// Conductivity of the mixture, registered as kappa (moldHeatFlux reads it)
volScalarField kappa
(
    IOobject
    (
        "kappa",
        runTime.timeName(),
        mesh,
        IOobject::NO_READ,
        IOobject::NO_WRITE
    ),
    min(max(alpha1, scalar(0)), scalar(1))*(kappa1 - kappa2) + kappa2
);

// SMC volume flux of the time step (from rhoPhi, see updateProperties.H)
surfaceScalarField alphaPhiStep
(
    IOobject
    (
        "alphaPhiStep",
        runTime.timeName(),
        mesh,
        IOobject::NO_READ,
        IOobject::NO_WRITE
    ),
    fvc::interpolate(alpha1)*phi
);

// Heat-capacity flux of the energy equation
surfaceScalarField rhoCpPhi
(
    IOobject
    (
        "rhoCpPhi",
        runTime.timeName(),
        mesh,
        IOobject::NO_READ,
        IOobject::NO_WRITE
    ),
    fvc::interpolate(rhoCp)*phi
);


#include "readGravitationalAcceleration.H"
#include "readhRef.H"
#include "gh.H"


volScalarField p
(
    IOobject
    (
        "p",
        runTime.timeName(),
        mesh,
        IOobject::NO_READ,
        IOobject::AUTO_WRITE
    ),
    p_rgh + rho*gh
);

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell
(
    p,
    p_rgh,
    pimple.dict(),
    pRefCell,
    pRefValue
);

if (p_rgh.needReference())
{
    p += dimensionedScalar
    (
        "p",
        p.dimensions(),
        pRefValue - getRefCellValue(p, pRefCell)
    );
    p_rgh = p - rho*gh;
}

// The air's density at the pressure read (a restart: the one it left)
if (airCompressible)
{
    #include "airDensity.H"
    rho2.oldTime() = rho2;
    rho = alpha1*rho1 + alpha2*rho2;
    rho.oldTime() = rho;
}

// The SMC's compressibility at the start, for the first pressure equation (with
// psi1 = 0 a charge that fills a closed mold would be incompressible against the
// closing mold); rho1 stays as read (a restart's is the EOS's of its p), and a
// restart reads psi1 as the run left it
if (!psi1.headerOk())
{
    volScalarField rho1Start("rho1Start", rho1);
    compaction.correct(p, rho1Start, psi1);
}

mesh.setFluxRequired(p_rgh.name());
mesh.setFluxRequired(alpha1.name());

// Face velocity of the moving mesh (the mesh always moves)
Info<< "Constructing face velocity Uf\n" << endl;
surfaceVectorField Uf
(
    IOobject
    (
        "Uf",
        runTime.timeName(),
        mesh,
        IOobject::READ_IF_PRESENT,
        IOobject::AUTO_WRITE
    ),
    fvc::interpolate(U)
);

// moveMold.H scales U, Uf and p_rgh to a new closing speed before the step's
// first ddt: their old-time values must be stored by the time increment, not
// made lazily from the scaled fields on first use (a restart's first step
// would then start from another state than the uninterrupted run's)
U.oldTime();
Uf.oldTime();
p_rgh.oldTime();
p.oldTime();

// 1/A of the momentum equation, kept for correctPhi after the mesh motion
// (written: a restart's first correctPhi weighs the flux as the run did)
tmp<volScalarField> rAU
(
    new volScalarField
    (
        IOobject
        (
            "rAU",
            runTime.timeName(),
            mesh,
            IOobject::READ_IF_PRESENT,
            IOobject::AUTO_WRITE
        ),
        mesh,
        dimensionedScalar("rAU", dimTime/dimDensity, 1)
    )
);

#include "createMRF.H"
#include "createFvOptions.H"
