// The compressible air's cells that the paste has closed in (airClosedIn = 1):
// the regions of cells holding air (alpha1 < 1 - 1e-6), bounded by full
// cells, that reach no open face of the vent. Only there the air's
// compressibility enters the pressure equation: air still open to the vent
// leaves by it at the ambient pressure, and its compressibility there only
// softens the outer iterations at the front (docs/foam.md, Air closed in by
// the paste)
{
    const scalar full = 1 - 1e-6;
    const scalarField& a = alpha1.primitiveField();
    const labelUList& own = mesh.owner();
    const labelUList& nei = mesh.neighbour();

    // faces with a full cell on either side bound the regions
    boolList blocked(mesh.nFaces(), false);
    forAll(nei, facei)
    {
        blocked[facei] = a[own[facei]] >= full || a[nei[facei]] >= full;
    }
    forAll(alpha1.boundaryField(), patchi)
    {
        // (an empty patch has no fvPatch faces: its faces stay unblocked)
        const fvPatchScalarField& ap = alpha1.boundaryField()[patchi];
        const scalarField inside(ap.patchInternalField());
        const scalarField other
        (
            ap.coupled() ? ap.patchNeighbourField()() : inside
        );
        forAll(ap, i)
        {
            blocked[ap.patch().start() + i] =
                inside[i] >= full || other[i] >= full;
        }
    }
    const regionSplit regions(mesh, blocked);

    // regions with a cell at an open vent face (the vent condition's
    // fixed-value fraction on U below 1: its cell below alphaClosed)
    boolList open(regions.nRegions(), false);
    const fvPatchVectorField& Uvent = U.boundaryField()[ventPatchi];
    if (isA<mixedFvPatchVectorField>(Uvent))
    {
        const scalarField& shut =
            refCast<const mixedFvPatchVectorField>(Uvent).valueFraction();
        const labelUList& cells = mesh.boundary()[ventPatchi].faceCells();
        forAll(cells, i)
        {
            if (shut[i] < 1)
            {
                open[regions[cells[i]]] = true;
            }
        }
    }
    Pstream::listCombineGather(open, orEqOp<bool>());
    Pstream::listCombineScatter(open);

    label closedIn = 0;
    forAll(airClosedIn, celli)
    {
        const bool closed = a[celli] < full && !open[regions[celli]];
        airClosedIn[celli] = closed;
        closedIn += closed;
    }
    airClosedIn.correctBoundaryConditions();
    reduce(closedIn, sumOp<label>());
    if (closedIn)
    {
        Info<< "Air: " << closedIn << " cells closed in by the paste" << endl;
    }
}
