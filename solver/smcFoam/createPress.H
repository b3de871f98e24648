// The press: controller (constant/pressProperties), mold patches, gap,
// sensors and postProcessing/press.dat

pressController press(mesh);

const label topPatchi = mesh.boundaryMesh().findPatchID(press.topPatch());
const label bottomPatchi = mesh.boundaryMesh().findPatchID(press.bottomPatch());
const label ventPatchi = mesh.boundaryMesh().findPatchID(press.ventPatch());

if (topPatchi < 0 || bottomPatchi < 0 || ventPatchi < 0)
{
    FatalErrorInFunction
        << "pressProperties names patches the mesh does not have: topPatch "
        << press.topPatch() << ", bottomPatch " << press.bottomPatch()
        << ", ventPatch " << press.ventPatch() << nl
        << "    mesh patches: " << mesh.boundaryMesh().names()
        << exit(FatalError);
}

// Gap h: the mesh spans z in [0, h] (bottom mold at z = 0)
scalar h = gMax(mesh.points().component(vector::Z)());
{
    const scalar zMin = gMin(mesh.points().component(vector::Z)());
    if (mag(zMin) > 1e-9*h || h <= 0)
    {
        FatalErrorInFunction
            << "smcFoam scales the mesh in z about z = 0: the mesh must span"
            << " z in [0, h] (bottom mold at z = 0), but it spans ["
            << zMin << ", " << h << "]"
            << exit(FatalError);
    }
}
scalar hdot = 0;

// The gap at the start of the time step (moveMold.H, squeezeMesh.H)
scalar hStart = h;

// Sensors: the bottom-mold faces nearest each sensor's x (a column of faces
// in a 3D strip, their average is the sensor's value). The mesh moves in z
// only, so the faces are found once.
List<labelList> sensorFaces(press.sensorNames().size());
{
    const vectorField& Cf = mesh.boundary()[bottomPatchi].Cf();
    const scalar xSpan =
        gMax(mesh.points().component(vector::X)())
      - gMin(mesh.points().component(vector::X)());

    forAll(sensorFaces, s)
    {
        const scalar xs = press.sensorX()[s];
        scalar dMin = GREAT;
        forAll(Cf, facei)
        {
            dMin = min(dMin, mag(Cf[facei].x() - xs));
        }
        reduce(dMin, minOp<scalar>());

        DynamicList<label> faces;
        forAll(Cf, facei)
        {
            if (mag(Cf[facei].x() - xs) <= dMin + 1e-9*xSpan)
            {
                faces.append(facei);
            }
        }
        sensorFaces[s].transfer(faces);

        Info<< "Sensor " << press.sensorNames()[s] << " at x = " << xs
            << ": " << returnReduce(sensorFaces[s].size(), sumOp<label>())
            << " face(s) of " << press.bottomPatch() << " at |dx| = " << dMin
            << endl;
    }
}

// SMC mass that left through the vent (scaled to the tool width)
scalar smcOut = 0;

// Has the paste's front reached the tool's end (pressForce.H)? In force
// control from then on (the hold) the time step may grow to controlDict's
// maxDeltaTFilled (default maxDeltaT): the charge is at rest and its
// pressure relaxes slowly
bool filled = false;

// The controller's state, smcOut and the mold speed at write times
// (<time>/uniform), so that a run started from a written time continues
// where it was
IOdictionary pressState
(
    IOobject
    (
        "pressState",
        runTime.timeName(),
        "uniform",
        runTime,
        IOobject::READ_IF_PRESENT,
        IOobject::AUTO_WRITE
    )
);

press.start(runTime.value(), h);
const bool restart = pressState.found("switched");
if (restart)
{
    press.restore(pressState);
    smcOut = pressState.get<scalar>("smcOut");
    hdot = pressState.get<scalar>("moldSpeed");     // the last step's
    filled = pressState.lookupOrDefault("filled", false);
}

// postProcessing/press.dat: one line per time step; a restart appends (the
// lines after the restart time from before are superseded: post keeps the
// last line of a time)
autoPtr<OFstream> pressFilePtr;
if (Pstream::master())
{
    const fileName dir(runTime.globalPath()/"postProcessing");
    mkDir(dir);
    const bool append = restart && isFile(dir/"press.dat");
    pressFilePtr.reset
    (
        new OFstream
        (
            dir/"press.dat",
            IOstream::ASCII,
            IOstream::currentVersion,
            IOstream::UNCOMPRESSED,
            append
        )
    );
    OFstream& os = pressFilePtr();
    os.precision(10);
    if (!append)
    {
        os  << "# t h hdot F mode smcMass smcOut Axx Ayy Axy X";
        for (const word& name : press.sensorNames())
        {
            os  << " p_" << name;
        }
        os  << endl;
    }
}
