/*---------------------------------------------------------------------------*\
  foamsmc: compression molding of SMC
\*---------------------------------------------------------------------------*/

#include "bundleCloud.H"
#include "fvMatrices.H"
#include "fvmSup.H"
#include "IFstream.H"
#include "OFstream.H"
#include "OSspecific.H"
#include "clockTime.H"
#include <sstream>

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
    defineTypeNameAndDebug(bundleCloud, 0);
}

// Least-squares sums per point: w, w d (3), w d d (6), w u (3), w d u (9)
static const Foam::label nSums = 22;


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::bundleCloud::read(const fileName& file)
{
    IFstream is(file);
    if (!is.good())
    {
        FatalErrorInFunction
            << "cannot read the bundles file " << file
            << " (foamsmc build-case writes it when the case has bundles)"
            << exit(FatalError);
    }

    DynamicList<point> x;
    DynamicList<label> start, sheet, tagged;
    std::string line;
    is.getLine(line);                       // header
    label lineNo = 1, last = -1;
    while (is.good() && !is.eof())
    {
        is.getLine(line);
        ++lineNo;
        if (line.find_first_not_of(" \t\r") == std::string::npos)
        {
            continue;
        }
        for (char& c : line)
        {
            if (c == ',') c = ' ';
        }
        std::istringstream s(line);
        label b, node, sh, tag;
        scalar px, py, pz;
        if (!(s >> b >> node >> px >> py >> pz >> sh >> tag))
        {
            FatalErrorInFunction
                << file << " line " << lineNo << ": expected "
                << "bundle,node,x,y,z,sheet,tagged" << exit(FatalError);
        }
        if (b != last)
        {
            start.append(x.size());
            sheet.append(sh);
            tagged.append(tag);
            last = b;
        }
        x.append(point(px, py, pz));
    }
    start.append(x.size());

    x_.transfer(x);
    start_.transfer(start);
    sheet_.transfer(sheet);
    tagged_.transfer(tagged);
}


void Foam::bundleCloud::setSegments()
{
    DynamicList<labelPair> seg;
    for (label b = 0; b < size(); ++b)
    {
        for (label i = start_[b]; i < start_[b + 1] - 1; ++i)
        {
            seg.append(labelPair(i, i + 1));
        }
    }
    segments_.transfer(seg);
    rest_.setSize(segments_.size());
    forAll(segments_, s)
    {
        rest_[s] = mag(x_[segments_[s].second()] - x_[segments_[s].first()]);
    }
}


void Foam::bundleCloud::update(const pointField& q, neighbourList& list) const
{
    // Where a point or the closing mesh moved by half the skin, the list
    // may miss a cell now within the radius: search those points again
    const scalar span = boundBox(mesh_.points(), true).span().z();
    const bool all =
        list.at.size() != q.size() || mag(span - list.span) > 0.5*skin_;
    if (all)
    {
        list.cells.setSize(q.size());
        list.at = q;
        list.span = span;
    }
    autoPtr<indexedOctree<treeDataPoint>> tree;
    const scalar reach2 = sqr(radius_ + skin_);
    forAll(q, j)
    {
        if (all || magSqr(q[j] - list.at[j]) > sqr(0.5*skin_))
        {
            if (!tree.valid())
            {
                tree = cellTree();
                if (!tree.valid())
                {
                    // no cells on this rank
                    for (labelList& l : list.cells) l.clear();
                    list.at = q;
                    return;
                }
            }
            list.cells[j] = tree().findSphere(q[j], reach2);
            list.at[j] = q[j];
            ++searches_;
        }
        else
        {
            ++reuses_;
        }
    }
}


Foam::tmp<Foam::vectorField> Foam::bundleCloud::sample
(
    const volVectorField& U,
    const volScalarField& alpha,
    const pointField& pts,
    neighbourList& list
) const
{
    const vectorField& C = mesh_.C().primitiveField();
    const scalarField& V = mesh_.V().field();
    const Vector<label>& D = mesh_.geometricD();
    const label n = pts.size();

    const pointField q(inPlane(pts));
    update(q, list);
    autoPtr<indexedOctree<treeDataPoint>> tree;

    scalarField r(n, radius_);
    List<scalar> S(nSums*n, Zero);
    labelList todo(identity(n));

    for (label pass = 0; pass < 6 && returnReduce(todo.size(), sumOp<label>()); ++pass)
    {
        for (const label j : todo)
        {
            scalar* s = &S[nSums*j];
            for (label k = 0; k < nSums; ++k) s[k] = 0;
            if (C.empty()) continue;

            // Past three passes the phase fraction no longer gates (a point
            // out of the SMC's reach takes whatever flows nearest)
            const bool gate = pass < 3;
            const scalar twoSigma2 = 2*sqr(0.5*r[j]);
            const scalar r2 = sqr(r[j]);
            if (pass > 0 && !tree.valid())
            {
                tree = cellTree();
            }
            const labelList found
            (
                pass == 0 ? labelList() : tree().findSphere(q[j], r2)
            );
            for (const label i : pass == 0 ? list.cells[j] : found)
            {
                const vector d(C[i] - q[j]);
                if (pass == 0 && magSqr(d) > r2) continue;
                const scalar w =
                    (gate ? max(alpha[i], scalar(0)) : scalar(1))
                   *V[i]*exp(-magSqr(d)/twoSigma2);
                const vector& u = U[i];
                s[0] += w;
                s[1] += w*d.x(); s[2] += w*d.y(); s[3] += w*d.z();
                s[4] += w*d.x()*d.x(); s[5] += w*d.x()*d.y();
                s[6] += w*d.x()*d.z(); s[7] += w*d.y()*d.y();
                s[8] += w*d.y()*d.z(); s[9] += w*d.z()*d.z();
                s[10] += w*u.x(); s[11] += w*u.y(); s[12] += w*u.z();
                for (label a = 0; a < 3; ++a)
                {
                    for (label c = 0; c < 3; ++c)
                    {
                        s[13 + 3*a + c] += w*d[a]*u[c];
                    }
                }
            }
        }

        if (Pstream::parRun())
        {
            Pstream::listCombineGather(S, plusEqOp<scalar>());
            Pstream::listCombineScatter(S);
        }

        DynamicList<label> again;
        for (const label j : todo)
        {
            if (S[nSums*j] <= 0)
            {
                r[j] *= 2;
                again.append(j);
            }
        }
        todo.transfer(again);
    }

    tmp<vectorField> tu(new vectorField(n, Zero));
    vectorField& u = tu.ref();
    forAll(pts, j)
    {
        const scalar* s = &S[nSums*j];
        if (s[0] <= 0) continue;

        vector m(s[1], s[2], s[3]);
        tensor G(s[4], s[5], s[6], s[5], s[7], s[8], s[6], s[8], s[9]);
        const vector b0(s[10], s[11], s[12]);
        tensor B(s[13], s[14], s[15], s[16], s[17], s[18], s[19], s[20], s[21]);

        // Directions the mesh does not resolve (empty) carry no gradient
        for (direction a = 0; a < 3; ++a)
        {
            if (D[a] == -1)
            {
                m[a] = 0;
                for (direction c = 0; c < 3; ++c)
                {
                    G[3*a + c] = G[3*c + a] = (a == c ? s[0]*sqr(r[j]) : 0);
                    B[3*a + c] = 0;
                }
            }
        }
        G += tensor::I*1e-12*s[0]*sqr(r[j]);

        // Value of the fitted u = a + g.d at d = 0: Schur complement of the
        // gradient block; the plain weighted mean when the neighbourhood
        // cannot carry a gradient
        const tensor Ginv(inv(G));
        const scalar den = s[0] - (m & Ginv & m);
        u[j] = den > 1e-6*s[0] ? (b0 - ((m & Ginv) & B))/den : b0/s[0];
    }
    return tu;
}


Foam::autoPtr<Foam::indexedOctree<Foam::treeDataPoint>>
Foam::bundleCloud::cellTree() const
{
    const vectorField& C = mesh_.C().primitiveField();
    autoPtr<indexedOctree<treeDataPoint>> tree;
    if (C.size())
    {
        treeBoundBox bb(C);
        bb.inflate(1e-6);
        tree.reset
        (
            new indexedOctree<treeDataPoint>(treeDataPoint(C), bb, 10, 10, 3)
        );
    }
    return tree;
}


Foam::tmp<Foam::pointField>
Foam::bundleCloud::inPlane(const pointField& pts) const
{
    // A direction the mesh does not resolve (empty, one cell) has no
    // distance: the points are seen in the mesh's mid-plane there
    tmp<pointField> tq(new pointField(pts));
    const point mid(boundBox(mesh_.points(), true).centre());
    const Vector<label>& D = mesh_.geometricD();
    for (direction a = 0; a < 3; ++a)
    {
        if (D[a] == -1)
        {
            tq.ref().replace(a, mid[a]);
        }
    }
    return tq;
}


void Foam::bundleCloud::couple
(
    const pointField& centres,
    const volScalarField& alpha,
    const volScalarField& mu,
    const vectorField& uRel,
    const List<symmTensor>& resistance
)
{
    const vectorField& C = mesh_.C().primitiveField();
    const scalarField& V = mesh_.V().field();
    const pointField q(inPlane(centres));
    const label n = q.size();
    update(q, centreList_);

    // Gaussian weights alpha V exp(-d^2/(2 (r/2)^2)) of this rank's cells
    // around each centre, kept for the reaction, and their sums over all
    // ranks
    labelListList cells(n);
    List<scalarField> weights(n);
    scalarField W(n, Zero), Weta(n, Zero);
    const scalar twoSigma2 = 2*sqr(0.5*radius_);
    const scalar r2 = sqr(radius_);
    forAll(q, j)
    {
        DynamicList<label> in(centreList_.cells[j].size());
        DynamicList<scalar> win(centreList_.cells[j].size());
        for (const label i : centreList_.cells[j])
        {
            const scalar d2 = magSqr(C[i] - q[j]);
            if (d2 > r2) continue;
            const scalar w =
                max(alpha[i], scalar(0))*V[i]*exp(-d2/twoSigma2);
            in.append(i);
            win.append(w);
            W[j] += w;
            Weta[j] += w*mu[i];
        }
        cells[j].transfer(in);
        weights[j].transfer(win);
    }
    if (Pstream::parRun())
    {
        Pstream::listCombineGather(W, plusEqOp<scalar>());
        Pstream::listCombineScatter(W);
        Pstream::listCombineGather(Weta, plusEqOp<scalar>());
        Pstream::listCombineScatter(Weta);
    }

    // Drag and its power; a segment with no SMC in reach feels none
    power_ = 0;
    scalarField k(n, Zero);
    forAll(q, j)
    {
        const scalar eta = W[j] > 0 ? Weta[j]/W[j] : 0;
        drag_[j] = eta*rest_[j]*(resistance[j] & uRel[j]);
        power_ += drag_[j] & uRel[j];
        k[j] = eta*rest_[j]*cPar_;
    }

    reactionF_ = Zero;
    reactionK_ = 0;
    if (twoWay_)
    {
        forAll(q, j)
        {
            if (W[j] <= 0) continue;
            forAll(cells[j], c)
            {
                const label i = cells[j][c];
                const scalar f = weights[j][c]/(W[j]*V[i]);
                reactionF_[i] -= f*drag_[j];
                reactionK_[i] += f*k[j];
            }
        }
    }
}


Foam::scalar Foam::bundleCloud::project(pointField& x) const
{
    // Symmetric Gauss-Seidel over the links, each moving both ends by half
    // the length defect along the link
    scalar err = 0;
    for (label sweep = 0; sweep < 200; ++sweep)
    {
        err = 0;
        for (label pass = 0; pass < 2; ++pass)
        {
            for (label k = 0; k < segments_.size(); ++k)
            {
                const label s = pass == 0 ? k : segments_.size() - 1 - k;
                point& a = x[segments_[s].first()];
                point& b = x[segments_[s].second()];
                const vector d(b - a);
                const scalar l = mag(d);
                err = max(err, mag(l/rest_[s] - 1));
                const vector c(0.5*(l - rest_[s])/max(l, VSMALL)*d);
                a += c;
                b -= c;
            }
        }
        if (err < 1e-10) break;
    }
    return err;
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::bundleCloud::bundleCloud(const fvMesh& mesh)
:
    mesh_(mesh),
    dict_
    (
        IOobject
        (
            "bundleProperties",
            mesh.time().constant(),
            mesh,
            IOobject::MUST_READ,
            IOobject::NO_WRITE
        )
    ),
    cPar_(dict_.get<scalar>("dragParallel")),
    cPerp_(dict_.get<scalar>("dragNormal")),
    radius_(0),
    power_(0),
    twoWay_(true),
    cpuTime_(0),
    skin_(0),
    searches_(0),
    reuses_(0)
{
    const word coupling(dict_.lookupOrDefault<word>("coupling", "twoWay"));
    if (coupling != "twoWay" && coupling != "oneWay")
    {
        FatalIOErrorInFunction(dict_)
            << "coupling " << coupling << ": expected twoWay or oneWay"
            << exit(FatalIOError);
    }
    twoWay_ = coupling == "twoWay";

    const fileName name(dict_.lookupOrDefault<fileName>("file", "bundles.csv"));
    const fileName root(mesh.time().globalPath());

    // Rest lengths from the stack as built; positions of the current time
    // when it has them (a restart)
    read(root/mesh.time().constant()/name);
    setSegments();
    const fileName now(root/mesh.time().timeName()/name);
    if (isFile(now))
    {
        const labelList start0(start_);
        read(now);
        if (start_ != start0)
        {
            FatalErrorInFunction
                << now << " has other bundles than "
                << root/mesh.time().constant()/name << exit(FatalError);
        }
    }

    // Search radius: the segment length or 1.5 cell sizes (a neighbourhood
    // the least squares can fit a gradient over), unless given
    scalar cell = 0;
    const Vector<label>& D = mesh.geometricD();
    forAll(mesh.cells(), celli)
    {
        const boundBox bb(mesh.cells()[celli].points(mesh.faces(), mesh.points()));
        for (direction a = 0; a < 3; ++a)
        {
            if (D[a] == 1) cell = max(cell, bb.span()[a]);
        }
    }
    reduce(cell, maxOp<scalar>());
    radius_ = dict_.lookupOrDefault<scalar>
    (
        "radius",
        max(rest_.size() ? max(rest_) : scalar(0), 1.5*cell)
    );
    skin_ = dict_.lookupOrDefault<scalar>("skin", 0.2*radius_);
    drag_.setSize(segments_.size(), Zero);
    reactionF_.setSize(mesh.nCells(), Zero);
    reactionK_.setSize(mesh.nCells(), Zero);

    Info<< "Bundles: " << size() << " bundles, " << segments_.size()
        << " segments from " << name << ", search radius " << radius_
        << " m, " << coupling << " coupling" << nl << endl;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::scalar Foam::bundleCloud::lengthError() const
{
    scalar err = 0;
    forAll(segments_, s)
    {
        const scalar l =
            mag(x_[segments_[s].second()] - x_[segments_[s].first()]);
        err = max(err, mag(l/rest_[s] - 1));
    }
    return err;
}


void Foam::bundleCloud::move
(
    const volVectorField& U,
    const volScalarField& alpha,
    const volScalarField& mu,
    const scalar dt
)
{
    clockTime timer;

    // Midpoint rule in the flow of the step
    const vectorField v0(sample(U, alpha, x_, nodeList_));
    const pointField xh(x_ + 0.5*dt*v0);
    const vectorField vh(sample(U, alpha, xh, nodeList_));
    pointField x(x_ + dt*vh);

    // Between the molds (flat, the mesh's z range), a bundle radius away
    const boundBox bb(mesh_.points(), true);
    const scalar R = dict_.lookupOrDefault<scalar>("bundleRadius", 0);
    const scalar zLo = min(bb.min().z() + R, bb.centre().z());
    const scalar zHi = max(bb.max().z() - R, bb.centre().z());
    for (point& p : x)
    {
        p.z() = min(max(p.z(), zLo), zHi);
    }
    project(x);

    // Drag of each segment: the matrix velocity at its centre (the mean of
    // its nodes' midpoint samples, exact in a linear flow like the fit
    // itself) against its own; with it the reaction on the matrix
    pointField centres(segments_.size());
    vectorField uRel(segments_.size());
    List<symmTensor> resistance(segments_.size());
    forAll(segments_, s)
    {
        const label a = segments_[s].first(), b = segments_[s].second();
        centres[s] = 0.5*(xh[a] + xh[b]);
        const vector vs(0.5*(x[a] + x[b] - x_[a] - x_[b])/dt);
        uRel[s] = 0.5*(vh[a] + vh[b]) - vs;
        const vector p(normalised(x[b] - x[a]));
        resistance[s] = cPar_*sqr(p) + cPerp_*(symmTensor::I - sqr(p));
    }
    couple(centres, alpha, mu, uRel, resistance);

    x_.transfer(x);
    cpuTime_ += timer.elapsedTime();
}


Foam::vector Foam::bundleCloud::totalDrag() const
{
    return sum(drag_);
}


Foam::tmp<Foam::fvVectorMatrix>
Foam::bundleCloud::reaction(const volVectorField& U) const
{
    volScalarField::Internal K
    (
        IOobject("bundleK", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedScalar(dimDensity/dimTime, Zero)
    );
    volVectorField::Internal F
    (
        IOobject("bundleF", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedVector(dimForce/dimVolume, Zero)
    );
    K.field() = reactionK_;
    F.field() = reactionF_;

    // -K (U - U^n) + F
    tmp<fvVectorMatrix> tEqn(new fvVectorMatrix(U, dimForce));
    tEqn.ref() -= fvm::Sp(K, U);
    tEqn.ref() += F + K*U.oldTime()();
    return tEqn;
}


Foam::vector Foam::bundleCloud::totalReaction() const
{
    return gSum(reactionF_*mesh_.V().field());
}


void Foam::bundleCloud::write() const
{
    if (!Pstream::master())
    {
        return;
    }
    const Time& runTime = mesh_.time();
    const fileName root(runTime.globalPath());
    const fileName name(dict_.lookupOrDefault<fileName>("file", "bundles.csv"));

    mkDir(root/runTime.timeName());
    {
        OFstream os(root/runTime.timeName()/name);
        os.precision(10);
        os  << "bundle,node,x,y,z,sheet,tagged" << nl;
        for (label b = 0; b < size(); ++b)
        {
            for (label i = start_[b]; i < start_[b + 1]; ++i)
            {
                os  << b << ',' << i - start_[b] << ',' << x_[i].x() << ','
                    << x_[i].y() << ',' << x_[i].z() << ',' << sheet_[b]
                    << ',' << tagged_[b] << nl;
            }
        }
    }

    // Legacy VTK polydata, one polyline per bundle (ParaView, pyvista)
    mkDir(root/"VTK");
    OFstream os(root/"VTK"/("bundles_" + runTime.timeName() + ".vtk"));
    os.precision(10);
    os  << "# vtk DataFile Version 3.0" << nl
        << "bundles at t = " << runTime.timeName() << nl
        << "ASCII" << nl << "DATASET POLYDATA" << nl
        << "POINTS " << x_.size() << " double" << nl;
    for (const point& p : x_)
    {
        os  << p.x() << ' ' << p.y() << ' ' << p.z() << nl;
    }
    os  << "LINES " << size() << ' ' << size() + x_.size() << nl;
    for (label b = 0; b < size(); ++b)
    {
        os  << start_[b + 1] - start_[b];
        for (label i = start_[b]; i < start_[b + 1]; ++i)
        {
            os  << ' ' << i;
        }
        os  << nl;
    }
    os  << "CELL_DATA " << size() << nl;
    for (const word f : {"bundle", "sheet", "tagged"})
    {
        os  << "SCALARS " << f << " int 1" << nl << "LOOKUP_TABLE default"
            << nl;
        for (label b = 0; b < size(); ++b)
        {
            os  << (f == "bundle" ? b : f == "sheet" ? sheet_[b] : tagged_[b])
                << nl;
        }
    }
}


// ************************************************************************* //
