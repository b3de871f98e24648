/*---------------------------------------------------------------------------*\
  foamsmc: compression molding of SMC
\*---------------------------------------------------------------------------*/

#include "bundleCloud.H"
#include "rankShare.H"
#include "fvMatrices.H"
#include "fvmSup.H"
#include "fvmLaplacian.H"
#include "fvcLaplacian.H"
#include "zeroGradientFvPatchFields.H"
#include "fvcGrad.H"
#include "fvcDiv.H"
#include "IFstream.H"
#include "OFstream.H"
#include "OSspecific.H"
#include "cpuTime.H"
#include "ListListOps.H"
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
    length_.setSize(segments_.size());
    for (label b = 0; b < size(); ++b)
    {
        const label first = start_[b] - b, last = start_[b + 1] - b - 1;
        scalar L = 0;
        for (label s = first; s < last; ++s) L += rest_[s];
        for (label s = first; s < last; ++s) length_[s] = L;
    }
}


void Foam::bundleCloud::update
(
    const pointField& q,
    neighbourList& list,
    const pointField& centres
) const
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
    autoPtr<indexedOctree<treeDataPoint>> search;
    const scalar reach2 = sqr(radius_ + skin_);
    forAll(q, j)
    {
        if (all || magSqr(q[j] - list.at[j]) > sqr(0.5*skin_))
        {
            if (!search.valid())
            {
                search = tree(centres);
                if (!search.valid())
                {
                    // no cells on this rank
                    for (labelList& l : list.cells) l.clear();
                    list.at = q;
                    return;
                }
            }
            list.cells[j] = search().findSphere(q[j], reach2);
            list.at[j] = q[j];
            ++searches_;
        }
        else
        {
            ++reuses_;
        }
    }
}


void Foam::bundleCloud::fit
(
    const volVectorField& U,
    const volScalarField& alpha,
    const pointField& pts,
    const labelList& which,
    neighbourList& list,
    vectorField& a,
    tensorField& g
) const
{
    const vectorField& C = mesh_.C().primitiveField();
    const scalarField& V = mesh_.V().field();
    const Vector<label>& D = mesh_.geometricD();
    const label n = pts.size();

    const pointField q(inPlane(pts));
    update(q, list, C);
    autoPtr<indexedOctree<treeDataPoint>> cells;

    scalarField r(n, radius_);
    List<scalar> S(nSums*n, Zero);
    labelList todo(which);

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
            if (pass > 0 && !cells.valid())
            {
                cells = tree(C);
            }
            const labelList found
            (
                pass == 0 ? labelList() : cells().findSphere(q[j], r2)
            );
            for (const label i : pass == 0 ? list.cells[j] : found)
            {
                const vector d(C[i] - q[j]);
                if (pass == 0 && magSqr(d) > r2) continue;
                const scalar w =
                    // a trace of SMC (VOF smearing, ~1e-30 far from the
                    // front) counts as none: its weights would underflow
                    (gate ? (alpha[i] > 1e-6 ? alpha[i] : scalar(0)) : scalar(1))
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

    for (const label j : which)
    {
        const scalar* s = &S[nSums*j];
        a[j] = Zero;
        g[j] = Zero;
        if (s[0] <= 0) continue;

        // the sums relative to the weight: O(1) for any weight scale
        const scalar s0 = s[0];
        vector m(s[1]/s0, s[2]/s0, s[3]/s0);
        tensor G
        (
            s[4], s[5], s[6], s[5], s[7], s[8], s[6], s[8], s[9]
        );
        G /= s0;
        const vector b0(s[10]/s0, s[11]/s0, s[12]/s0);
        tensor B(s[13], s[14], s[15], s[16], s[17], s[18], s[19], s[20], s[21]);
        B /= s0;

        // Directions the mesh does not resolve (empty) carry no gradient
        for (direction a = 0; a < 3; ++a)
        {
            if (D[a] == -1)
            {
                m[a] = 0;
                for (direction c = 0; c < 3; ++c)
                {
                    G[3*a + c] = G[3*c + a] = (a == c ? sqr(r[j]) : 0);
                    B[3*a + c] = 0;
                }
            }
        }
        G += tensor::I*1e-12*sqr(r[j]);

        // The fitted u = a + d.g (d = C_i - q): a from the Schur complement
        // of the gradient block, then g = G^-1 (B - m a); the plain weighted
        // mean when the neighbourhood cannot carry a gradient
        const tensor Ginv(inv(G));
        const scalar den = 1 - (m & Ginv & m);
        if (den > 1e-6)
        {
            a[j] = (b0 - ((m & Ginv) & B))/den;
            g[j] = Ginv & (B - (m*a[j]));
        }
        else
        {
            a[j] = b0;
        }
    }
}


Foam::bundleCloud::cellFits Foam::bundleCloud::fitCells() const
{
    cellFits fits;
    fits.C = globalCentres();
    fits.a.setSize(fits.C.size(), Zero);
    fits.g.setSize(fits.C.size(), Zero);
    fits.fitted.setSize(fits.C.size(), false);

    // The centres within 2 cellReach_ of each (the nodes' walks)
    fits.around.setSize(fits.C.size());
    autoPtr<indexedOctree<treeDataPoint>> search(tree(fits.C));
    forAll(fits.C, m)
    {
        fits.around[m] = search().findSphere(fits.C[m], sqr(2*cellReach_));
    }
    return fits;
}


void Foam::bundleCloud::walk
(
    const cellFits& fits,
    const pointField& q,
    labelList& nearest
) const
{
    const pointField& centres = fits.C;
    const labelListList& around = fits.around;
    autoPtr<indexedOctree<treeDataPoint>> search;
    if (last_.size() != q.size())
    {
        last_.setSize(q.size());
        last_ = -1;
    }

    // To the closest of the centres around while one is closer. A point in
    // the mesh is within cellReach_ of its cell's centre, so where the walk
    // ends that close, the nearest is within 2 cellReach_ of it, among
    // those around, and the walk found it; otherwise (a first step, a point
    // out of the mesh) the octree finds it.
    nearest.setSize(q.size());
    const scalar reach2 = sqr(cellReach_);
    forAll(q, j)
    {
        label best = last_[j] < centres.size() ? last_[j] : -1;
        scalar d2 = best >= 0 ? magSqr(centres[best] - q[j]) : GREAT;
        for (label at = best; at >= 0; )
        {
            const label from = at;
            for (const label c : around[from])
            {
                const scalar e = magSqr(centres[c] - q[j]);
                if (e < d2)
                {
                    d2 = e;
                    at = c;
                }
            }
            best = at;
            if (at == from) break;
        }
        if ((best < 0 || d2 > reach2) && centres.size())
        {
            if (!search.valid()) search = tree(centres);
            best = search().findNearest(q[j], GREAT).index();
            ++searches_;
        }
        else
        {
            ++reuses_;
        }
        last_[j] = best;
        nearest[j] = best;
    }
}


Foam::tmp<Foam::vectorField> Foam::bundleCloud::sample
(
    const volVectorField& U,
    const volScalarField& alpha,
    cellFits& fits,
    const pointField& pts,
    labelList& nearest
) const
{
    const pointField q(inPlane(pts));
    walk(fits, q, nearest);

    // The fits at the centres nearest to some rank's points, not made yet
    // (most centres of a charge far from filling have no SMC in reach:
    // their fits would search ever wider, for no point)
    boolList need(fits.fitted);
    need = false;
    for (const label m : nearest)
    {
        if (m >= 0 && !fits.fitted[m]) need[m] = true;
    }
    if (Pstream::parRun())
    {
        Pstream::listCombineGather(need, orEqOp<bool>());
        Pstream::listCombineScatter(need);
    }
    const labelList which(findIndices(need, true));
    fit(U, alpha, fits.C, which, cellList_, fits.a, fits.g);
    UIndirectList<bool>(fits.fitted, which) = true;

    tmp<vectorField> tu(new vectorField(q.size(), Zero));
    vectorField& u = tu.ref();
    forAll(q, j)
    {
        const label m = nearest[j];
        if (m >= 0)
        {
            u[j] = fits.a[m] + ((q[j] - fits.C[m]) & fits.g[m]);
        }
    }
    return tu;
}


Foam::autoPtr<Foam::indexedOctree<Foam::treeDataPoint>>
Foam::bundleCloud::tree(const pointField& points)
{
    autoPtr<indexedOctree<treeDataPoint>> t;
    if (points.size())
    {
        treeBoundBox bb(points);
        bb.inflate(1e-6);
        t.reset
        (
            new indexedOctree<treeDataPoint>
            (
                treeDataPoint(points), bb, 10, 10, 3
            )
        );
    }
    return t;
}


Foam::tmp<Foam::pointField> Foam::bundleCloud::globalCentres() const
{
    List<pointField> all(Pstream::nProcs());
    all[Pstream::myProcNo()] = mesh_.C().primitiveField();
    Pstream::gatherList(all);
    Pstream::scatterList(all);
    return inPlane
    (
        ListListOps::combine<pointField>(all, accessOp<pointField>())
    );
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


void Foam::bundleCloud::weigh
(
    const pointField& centres,
    const labelList& nearest,
    const volScalarField& alpha,
    const volScalarField& mu
)
{
    const vectorField& C = mesh_.C().primitiveField();
    const scalarField& V = mesh_.V().field();
    const label n = centres.size();

    // Gaussian weights alpha V exp(-d^2/(2 (r/2)^2)) of this rank's cells
    // around every cell centre of all ranks (cellList_, kept by fit),
    // and their sums over all ranks
    kernelOffset_.setSize(n + 1);
    kernelOffset_[0] = 0;
    forAll(centres, m)
    {
        kernelOffset_[m + 1] = kernelOffset_[m] + cellList_.cells[m].size();
    }
    kernelCells_.setSize(kernelOffset_[n]);
    kernelWeights_.setSize(kernelOffset_[n]);
    W_.setSize(n);
    W_ = 0;
    scalarField Weta(n, Zero);
    const scalar twoSigma2 = 2*sqr(0.5*radius_);
    const scalar r2 = sqr(radius_);
    forAll(centres, m)
    {
        label k = kernelOffset_[m];
        for (const label i : cellList_.cells[m])
        {
            const scalar d2 = magSqr(C[i] - centres[m]);
            const scalar w =
                d2 > r2 || alpha[i] <= 1e-6
              ? scalar(0)
              : alpha[i]*V[i]*exp(-d2/twoSigma2);
            kernelCells_[k] = i;
            kernelWeights_[k++] = w;
            W_[m] += w;
            Weta[m] += w*mu[i];
        }
    }
    if (Pstream::parRun())
    {
        Pstream::listCombineGather(W_, plusEqOp<scalar>());
        Pstream::listCombineScatter(W_);
        Pstream::listCombineGather(Weta, plusEqOp<scalar>());
        Pstream::listCombineScatter(Weta);
    }

    // A segment takes the matrix of its nodes' nearest centres, half each
    // (one with no SMC in reach feels none)
    forAll(segments_, j)
    {
        const label ends[2] =
        {
            nearest[segments_[j].first()], nearest[segments_[j].second()]
        };
        scalar eta = 0;
        for (const label m : ends)
        {
            if (m >= 0 && W_[m] > 0) eta += 0.5*Weta[m]/W_[m];
        }
        eta_[j] = eta;
    }
}


void Foam::bundleCloud::react
(
    const labelPair& segments,
    const vectorField& uRel,
    const List<symmTensor>& R,
    const vectorField& p,
    const labelList& nearest,
    const boolList& held
)
{
    const scalarField& V = mesh_.V().field();

    // Drag and its power
    power_ = 0;
    drag_ = Zero;
    for (label j = segments.first(); j < segments.second(); ++j)
    {
        drag_[j] = eta_[j]*rest_[j]*(R[j] & uRel[j]);
        power_ += drag_[j] & uRel[j];
    }
    reduce(power_, sumOp<scalar>());

    reactionF_ = Zero;
    reactionK_ = 0;
    stiffness_ = Zero;
    for (fourthMoment& B : moment_) B = fourthMoment();
    if (!twoWay_)
    {
        return;
    }

    // Each segment's share at its nodes' nearest centres (half each, all
    // at one where the other has no SMC in reach): the reaction, the
    // implicit coefficient of a segment contact held, and the stretching
    // resistance of its bundle as a rigid rod, eta cPar L^2/12 per length
    // (the tension eta cPar D (L^2/4 - s^2)/2 averaged along it)
    const label n = W_.size();
    vectorField F(n, Zero);
    scalarField K(n, Zero);
    List<fourthMoment> B(n);
    symmTensorField T(n, Zero);
    for (label j = segments.first(); j < segments.second(); ++j)
    {
        // the centres with SMC in reach, once each
        const label ma = nearest[segments_[j].first()];
        const label mb = nearest[segments_[j].second()];
        label m2[2], shares = 0;
        for (const label m : {ma, mb == ma ? label(-1) : mb})
        {
            if (m >= 0 && W_[m] > 0) m2[shares++] = m;
        }
        if (!shares) continue;
        const scalar f = 1.0/shares;
        const scalar k = held[j] ? eta_[j]*rest_[j]*cPar_ : 0;
        const scalar stretch = eta_[j]*rest_[j]*cPar_*sqr(length_[j])/12;
        for (label e = 0; e < shares; ++e)
        {
            F[m2[e]] += f*drag_[j];
            K[m2[e]] += f*k;
            B[m2[e]].add(p[j], f*stretch);
            T[m2[e]] += f*stretch*cmptMag(sqr(p[j]));
        }
    }

    // (every rank's share of the segments, summed)
    if (Pstream::parRun())
    {
        Pstream::listCombineGather(F, plusEqOp<vector>());
        Pstream::listCombineScatter(F);
        Pstream::listCombineGather(K, plusEqOp<scalar>());
        Pstream::listCombineScatter(K);
        Pstream::listCombineGather(T, plusEqOp<symmTensor>());
        Pstream::listCombineScatter(T);
        scalarField b(15*n);
        forAll(B, m)
        {
            for (label c = 0; c < 15; ++c) b[15*m + c] = B[m].components()[c];
        }
        Pstream::listCombineGather(b, plusEqOp<scalar>());
        Pstream::listCombineScatter(b);
        forAll(B, m)
        {
            for (label c = 0; c < 15; ++c) B[m].components()[c] = b[15*m + c];
        }
    }

    // ... spread over the cells around each centre with the Gaussian
    // weights, normalised: the matrix receives the opposite of the drag
    forAll(W_, m)
    {
        if (W_[m] <= 0) continue;
        for (label c = kernelOffset_[m]; c < kernelOffset_[m + 1]; ++c)
        {
            if (kernelWeights_[c] <= 0) continue;
            const label i = kernelCells_[c];
            const scalar f = kernelWeights_[c]/(W_[m]*V[i]);
            reactionF_[i] -= f*F[m];
            reactionK_[i] += f*K[m];
            moment_[i].add(B[m], f);
            stiffness_[i] += f*T[m];
        }
    }
}


Foam::Pair<Foam::scalar> Foam::bundleCloud::moldRange() const
{
    // Between the molds (flat, the mesh's z range), half the contact
    // thickness away (a bundle radius unless contactThickness is given)
    const boundBox bb(mesh_.points(), true);
    const scalar R = 0.5*bundleContact::thickness(dict_);
    return Pair<scalar>
    (
        min(bb.min().z() + R, bb.centre().z()),
        max(bb.max().z() - R, bb.centre().z())
    );
}


void Foam::bundleCloud::keepBetweenMolds
(
    pointField& x,
    const Pair<scalar>& z
) const
{
    for (point& p : x)
    {
        p.z() = min(max(p.z(), z.first()), z.second());
    }
}


Foam::symmTensor Foam::bundleCloud::resistance(const vector& p) const
{
    return cPar_*sqr(p) + cPerp_*(symmTensor::I - sqr(p));
}


Foam::List<Foam::symmTensor> Foam::bundleCloud::nodeMobility
(
    const pointField& x
) const
{
    // Half of each segment's drag resistance at each of its nodes
    List<symmTensor> Z(x.size(), Zero);
    scalar largest = 0;
    forAll(segments_, j)
    {
        const label a = segments_[j].first(), b = segments_[j].second();
        const symmTensor z
        (
            0.5*eta_[j]*rest_[j]*resistance(normalised(x[b] - x[a]))
        );
        Z[a] += z;
        Z[b] += z;
        largest = max(largest, 0.5*eta_[j]*rest_[j]*cPerp_);
    }
    // a node out of the SMC's reach (no drag) moves freely: the others'
    // contacts push it as far as they need
    const scalar floor = 1e-12*max(largest, VSMALL);
    List<symmTensor> M(x.size());
    forAll(Z, i)
    {
        M[i] = inv(Z[i] + floor*symmTensor::I);
    }
    return M;
}


void Foam::bundleCloud::touch
(
    pointField& x,
    const scalar dt,
    const Pair<scalar>& molds
)
{
    bundleContact& contact = contact_();
    const cpuTimePosix timer;
    contact.clearStatistics();
    contact.detect(x, segments_);
    contactSplit_[0] += timer.cpuTimeIncrement();
    const List<symmTensor> m(nodeMobility(x));
    contact.lubricate(x_, x, segments_, eta_, m, dt);
    contact.startSweeps(dt);
    contactSplit_[1] += timer.cpuTimeIncrement();
    auto sweep = [&](const bool plain)
    {
        sweepResidual_ = contact.separate(x, segments_, m, plain);
        keepBetweenMolds(x, molds);
        project(x);
        ++sweeps_;
    };
    sweeps_ = 0;
    do
    {
        sweep(false);
    } while (sweeps_ < contact.sweeps() && sweepResidual_ >= contact.tolerance());
    // Over-relaxed sweeps overshoot a pair by up to omega - 1 of its
    // correction: a last plain one takes each pair to its contact (an
    // isolated pair exactly)
    if (contact.overRelaxed())
    {
        sweep(true);
    }
    contactSplit_[2] += timer.cpuTimeIncrement();
    contact.finish(x, segments_);
    contactSplit_[3] += timer.cpuTimeIncrement();
}


Foam::scalar Foam::bundleCloud::project(pointField& x) const
{
    return project(x, labelPair(0, size()));
}


Foam::scalar Foam::bundleCloud::project
(
    pointField& x,
    const labelPair& bundles
) const
{
    // Per chain, Newton on the link multipliers: with node moves
    // dx_i = 2 (lambda_{i-1} s_{i-1} - lambda_i s_i) (equal node weights,
    // s_k = x_{k+1} - x_k) the linearised constraints |s_k|^2 = l_k^2 are
    // tridiagonal, 8 |s_k|^2 lambda_k - 4 s_k.s_{k-1} lambda_{k-1}
    // - 4 s_k.s_{k+1} lambda_{k+1} = l_k^2 - |s_k|^2 (Thomas algorithm).
    // Quadratic convergence, where Gauss-Seidel over the links (SHAKE)
    // converges slowly on a long chain.
    scalar err = 0;
    DynamicList<vector> s;
    DynamicList<scalar> lambda, cp, dp;
    for (label b = bundles.first(); b < bundles.second(); ++b)
    {
        const label first = start_[b], K = start_[b + 1] - first - 1;
        const label seg0 = first - b;
        if (K < 1) continue;
        s.setSize(K);
        lambda.setSize(K);
        cp.setSize(K);
        dp.setSize(K);
        scalar e = 0;
        for (label iter = 0; iter < 30; ++iter)
        {
            e = 0;
            for (label k = 0; k < K; ++k)
            {
                s[k] = x[first + k + 1] - x[first + k];
                e = max(e, mag(mag(s[k])/rest_[seg0 + k] - 1));
            }
            if (e < 1e-10) break;

            // forward sweep: sub-diagonal a_k = -4 s_k.s_{k-1}, diagonal
            // 8 |s_k|^2, super-diagonal c_k = -4 s_k.s_{k+1}
            for (label k = 0; k < K; ++k)
            {
                const scalar diag = 8*magSqr(s[k]);
                const scalar rhs = sqr(rest_[seg0 + k]) - magSqr(s[k]);
                const scalar sub = k > 0 ? -4*(s[k] & s[k - 1]) : 0;
                const scalar sup = k < K - 1 ? -4*(s[k] & s[k + 1]) : 0;
                const scalar den = diag - (k > 0 ? sub*cp[k - 1] : 0);
                cp[k] = sup/den;
                dp[k] = (rhs - (k > 0 ? sub*dp[k - 1] : 0))/den;
            }
            for (label k = K - 1; k >= 0; --k)
            {
                lambda[k] = dp[k] - (k < K - 1 ? cp[k]*lambda[k + 1] : 0);
            }
            for (label i = 0; i <= K; ++i)
            {
                vector dx(Zero);
                if (i > 0) dx += 2*lambda[i - 1]*s[i - 1];
                if (i < K) dx -= 2*lambda[i]*s[i];
                x[first + i] += dx;
            }
        }
        err = max(err, e);
    }
    return err;
}


void Foam::bundleCloud::gatherShares(pointField& x, labelList& nearest) const
{
    if (!Pstream::parRun()) return;
    const label me = Pstream::myProcNo();
    List<pointField> xs(Pstream::nProcs());
    List<labelList> ns(Pstream::nProcs());
    {
        const labelPair mine(rankShare(size()));
        const label n0 = start_[mine.first()];
        const label n = start_[mine.second()] - n0;
        xs[me] = SubList<point>(x, n, n0);
        ns[me] = SubList<label>(nearest, n, n0);
    }
    Pstream::gatherList(xs);
    Pstream::scatterList(xs);
    Pstream::gatherList(ns);
    Pstream::scatterList(ns);
    forAll(xs, proc)
    {
        const label n0 = start_[rankShare(size(), proc).first()];
        forAll(xs[proc], i)
        {
            x[n0 + i] = xs[proc][i];
            nearest[n0 + i] = ns[proc][i];
        }
    }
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
    cellReach_(0),
    power_(0),
    twoWay_(true),
    cpuTime_(0),
    skin_(0),
    searches_(0),
    reuses_(0),
    split_(scalar(0)),
    contactSplit_(scalar(0)),
    sweeps_(0),
    sweepResidual_(0)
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
    else if (mesh.time().value() > 0)
    {
        // A run resumed without its bundles would start them again from
        // the stack as built, against the matrix of this time
        FatalErrorInFunction
            << now << " is missing: a run resumed at t = "
            << mesh.time().timeName() << " s needs the bundles of that time "
            << "(written at every write time into the case folder, beside "
            << "the processor folders)" << exit(FatalError);
    }

    // Search radius: the segment length or 1.5 cell sizes (a neighbourhood
    // the least squares can fit a gradient over), unless given
    scalar cell = 0;
    cellReach_ = 0;
    const Vector<label>& D = mesh.geometricD();
    forAll(mesh.cells(), celli)
    {
        // (not reduced over the ranks: boundBox's default would)
        const pointField pts
        (
            mesh.cells()[celli].points(mesh.faces(), mesh.points())
        );
        const boundBox bb(pts, false);
        for (direction a = 0; a < 3; ++a)
        {
            if (D[a] == 1) cell = max(cell, bb.span()[a]);
        }
        for (const point& p : pts)
        {
            vector d(p - mesh.C()[celli]);
            for (direction a = 0; a < 3; ++a)
            {
                if (D[a] != 1) d[a] = 0;
            }
            cellReach_ = max(cellReach_, mag(d));
        }
    }
    reduce(cell, maxOp<scalar>());
    reduce(cellReach_, maxOp<scalar>());
    radius_ = dict_.lookupOrDefault<scalar>
    (
        "radius",
        max(rest_.size() ? max(rest_) : scalar(0), 1.5*cell)
    );
    skin_ = dict_.lookupOrDefault<scalar>("skin", 0.2*radius_);
    drag_.setSize(segments_.size(), Zero);
    eta_.setSize(segments_.size(), Zero);
    reactionF_.setSize(mesh.nCells(), Zero);
    reactionK_.setSize(mesh.nCells(), Zero);
    stiffness_.setSize(mesh.nCells(), Zero);
    moment_.setSize(mesh.nCells());
    stress0_.setSize(mesh.nCells(), Zero);
    stabilisation_ = dict_.lookupOrDefault<scalar>("stabilisation", 1);
    stabilisationIsotropic_ =
        dict_.lookupOrDefault<scalar>("stabilisationIsotropic", 0.1);
    stabilisationAcross_ =
        dict_.lookupOrDefault<scalar>("stabilisationAcross", 0.001);

    if (twoWay_)
    {
        readCoupling();
    }

    Info<< "Bundles: " << size() << " bundles, " << segments_.size()
        << " segments from " << name << ", search radius " << radius_
        << " m, " << coupling << " coupling";

    if (dict_.lookupOrDefault<bool>("contact", false))
    {
        contact_.reset
        (
            new bundleContact(dict_, dict_.get<scalar>("bundleRadius"))
        );
        Info<< ", contact";

        // A generated stack interpenetrates where it was drawn at random:
        // those overlaps are tolerated, never deepened (bundleContact)
        contact_->detect(x_, segments_);
        contact_->tolerate(x_, segments_);
        Info<< " (" << contact_->tolerated()
            << " overlapping segment pairs tolerated)";
    }
    Info<< nl << endl;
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
    // CPU seconds, as smcFoam's elapsedCpuTime they are compared with
    const cpuTimePosix timer;

    // Each rank moves its share of the bundles through the flow (each
    // chain on its own: the same as serial), then every rank has them all
    // for contact, the drag and the output. Midpoint rule in the flow of
    // the step (one set of fits for both).
    const labelPair mine(rankShare(size()));
    const label n0 = start_[mine.first()];
    const label nMine = start_[mine.second()] - n0;
    const label s0 = n0 - mine.first();
    const label s1 = start_[mine.second()] - mine.second();
    cellFits fits(fitCells());
    labelList nearestMine;
    const pointField xMine(SubList<point>(x_, nMine, n0));
    const vectorField v0(sample(U, alpha, fits, xMine, nearestMine));
    const vectorField vh
    (
        sample(U, alpha, fits, xMine + 0.5*dt*v0, nearestMine)
    );
    split_[0] += timer.cpuTimeIncrement();
    pointField x(x_);
    labelList nearest(x_.size(), -1);
    const Pair<scalar> molds(moldRange());

    // Segments the molds or contact moved: held by them, not by the flow
    boolList held(segments_.size(), false);
    const scalar tiny = 1e-9*radius_;
    auto hold = [&](const pointField& free, const label from, const label to)
    {
        for (label s = from; s < to; ++s)
        {
            const label a = segments_[s].first(), b = segments_[s].second();
            held[s] =
                held[s]
             || magSqr(x[a] - free[a]) > sqr(tiny)
             || magSqr(x[b] - free[b]) > sqr(tiny);
        }
    };
    {
        forAll(xMine, i)
        {
            x[n0 + i] = xMine[i] + dt*vh[i];
            nearest[n0 + i] = nearestMine[i];
        }
        const pointField free(x);
        keepBetweenMolds(x, molds);     // (the other shares come from their ranks)
        hold(free, s0, s1);
    }
    project(x, mine);
    gatherShares(x, nearest);
    split_[1] += timer.cpuTimeIncrement();

    // The matrix around the nodes' midpoint positions: the segments'
    // viscosity (contact mobilities, drag) and the weights of the reaction
    weigh(fits.C, nearest, alpha, mu);
    split_[3] += timer.cpuTimeIncrement();
    if (contact_.valid())
    {
        const pointField free(x);
        touch(x, dt, molds);
        hold(free, s0, s1);
    }
    split_[2] += timer.cpuTimeIncrement();

    // Drag of each segment: the matrix velocity at its centre (the mean of
    // its nodes' midpoint samples, exact in a linear flow like the fit
    // itself) against its own (contact included); with it the reaction on
    // the matrix
    vectorField uRel(segments_.size(), Zero);
    List<symmTensor> R(segments_.size(), Zero);
    vectorField p(segments_.size(), Zero);
    for (label s = s0; s < s1; ++s)
    {
        const label a = segments_[s].first(), b = segments_[s].second();
        const vector vs(0.5*(x[a] + x[b] - x_[a] - x_[b])/dt);
        uRel[s] = 0.5*(vh[a - n0] + vh[b - n0]) - vs;
        p[s] = normalised(x[b] - x[a]);
        R[s] = resistance(p[s]);
    }
    react(labelPair(s0, s1), uRel, R, p, nearest, held);
    if (twoWay_)
    {
        stress0_ = stress(fvc::grad(U))().primitiveField();
    }
    split_[3] += timer.cpuTimeIncrement();

    x_.transfer(x);
    cpuTime_ += timer.elapsedCpuTime();
}


Foam::vector Foam::bundleCloud::totalDrag() const
{
    return gSum(drag_);
}


Foam::tmp<Foam::volSymmTensorField>
Foam::bundleCloud::stress(const volTensorField& gradU) const
{
    tmp<volSymmTensorField> tsigma
    (
        new volSymmTensorField
        (
            IOobject("bundleStress", mesh_.time().timeName(), mesh_),
            mesh_,
            dimensionedSymmTensor(dimPressure, Zero),
            zeroGradientFvPatchField<symmTensor>::typeName
        )
    );
    symmTensorField& sigma = tsigma.ref().primitiveFieldRef();
    forAll(sigma, celli)
    {
        sigma[celli] = moment_[celli] && symm(gradU[celli]);
    }
    tsigma.ref().correctBoundaryConditions();
    return tsigma;
}


Foam::tmp<Foam::fvVectorMatrix> Foam::bundleCloud::reaction
(
    const volVectorField& U,
    const volTensorField& gradU
) const
{
    volVectorField::Internal F
    (
        IOobject("bundleF", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedVector(dimForce/dimVolume, Zero)
    );
    F.field() = reactionF_;
    volScalarField::Internal K
    (
        IOobject("bundleK", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedScalar(dimDensity/dimTime, Zero)
    );
    K.field() = reactionK_;

    // The drag was that of the flow the bundles moved through; what the
    // flow changes since then changes the bundles' tension with it, as a
    // rigid rod's would (an implicit -K (U - U^n) in its place would hold
    // the matrix to its last velocity, a rigid translation included, which
    // the bundles follow). Stabilised like the orientation tensor's fiber
    // stress by both-sides diffusion, here diagonal: only the face-normal
    // part of a laplacian is implicit, so each direction takes the
    // Gershgorin bound of sum w eta cPar l L^2/12 |p p| (which bounds B),
    // times 1 + stabilisationIsotropic. Planar bundles so leave the shear
    // across the gap alone, which they do not resist (an isotropic
    // diffusion there slows the outer iterations to their cap); tilted ones
    // resist it as much as they couple it (without that, the outer
    // iterations diverge by U_z).
    volSymmTensorField dSigma(stress(gradU));
    dSigma.primitiveFieldRef() -= stress0_;
    dSigma.correctBoundaryConditions();
    volSymmTensorField G
    (
        IOobject("bundleDiffusivity", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedSymmTensor(dimDynamicViscosity, Zero),
        zeroGradientFvPatchField<symmTensor>::typeName
    );
    forAll(stiffness_, celli)
    {
        const symmTensor& T = stiffness_[celli];
        G[celli] =
            stabilisation_
           *(
                (1 + stabilisationIsotropic_)
               *symmTensor
                (
                    T.xx() + T.xy() + T.xz(), 0, 0,
                    T.yy() + T.xy() + T.yz(), 0,
                    T.zz() + T.xz() + T.yz()
                )
              + stabilisationAcross_*tr(T)*symmTensor::I
            );
    }
    G.correctBoundaryConditions();

    tmp<fvVectorMatrix> tEqn(new fvVectorMatrix(U, dimForce));
    tEqn.ref() += F;
    tEqn.ref() -= fvm::Sp(K, U);
    tEqn.ref() += K*U.oldTime()();
    tEqn.ref() += fvc::div(dSigma);
    tEqn.ref() += fvm::laplacian(G, U) - fvc::laplacian(G, U);
    return tEqn;
}


Foam::vector Foam::bundleCloud::totalReaction() const
{
    return gSum(reactionF_*mesh_.V().field());
}


void Foam::bundleCloud::writeCoupling() const
{
    // The last step's reaction, for a restart to continue it exactly: the
    // drag's reaction, the held segments' coefficient, the stretching
    // resistance, its stress and the fourth moment (as 9 + 6 components)
    const word t(mesh_.time().timeName());
    auto io = [&](const word& name)
    {
        return IOobject(name, t, mesh_, IOobject::NO_READ, IOobject::NO_WRITE);
    };
    const dimensionSet dimB(dimDynamicViscosity);
    volVectorField F
    (
        io("bundleF"), mesh_, dimensionedVector(dimForce/dimVolume, Zero)
    );
    volScalarField K
    (
        io("bundleK"), mesh_, dimensionedScalar(dimDensity/dimTime, Zero)
    );
    volSymmTensorField T(io("bundleT"), mesh_, dimensionedSymmTensor(dimB, Zero));
    volSymmTensorField S0
    (
        io("bundleStress0"), mesh_, dimensionedSymmTensor(dimPressure, Zero)
    );
    volTensorField Ba(io("bundleBa"), mesh_, dimensionedTensor(dimB, Zero));
    volSymmTensorField Bb(io("bundleBb"), mesh_, dimensionedSymmTensor(dimB, Zero));
    F.primitiveFieldRef() = reactionF_;
    K.primitiveFieldRef() = reactionK_;
    T.primitiveFieldRef() = stiffness_;
    S0.primitiveFieldRef() = stress0_;
    forAll(moment_, i)
    {
        const FixedList<scalar, 15>& c = moment_[i].components();
        for (direction k = 0; k < 9; ++k) Ba[i].component(k) = c[k];
        for (direction k = 0; k < 6; ++k) Bb[i].component(k) = c[9 + k];
    }
    F.write();
    K.write();
    T.write();
    S0.write();
    Ba.write();
    Bb.write();
}


void Foam::bundleCloud::readCoupling()
{
    const word t(mesh_.time().timeName());
    auto io = [&](const word& name)
    {
        return IOobject(name, t, mesh_, IOobject::MUST_READ, IOobject::NO_WRITE);
    };
    if (!io("bundleF").typeHeaderOk<volVectorField>(true))
    {
        return;
    }
    reactionF_ = volVectorField(io("bundleF"), mesh_).primitiveField();
    reactionK_ = volScalarField(io("bundleK"), mesh_).primitiveField();
    stiffness_ = volSymmTensorField(io("bundleT"), mesh_).primitiveField();
    stress0_ = volSymmTensorField(io("bundleStress0"), mesh_).primitiveField();
    const volTensorField Ba(io("bundleBa"), mesh_);
    const volSymmTensorField Bb(io("bundleBb"), mesh_);
    forAll(moment_, i)
    {
        FixedList<scalar, 15>& c = moment_[i].components();
        for (direction k = 0; k < 9; ++k) c[k] = Ba[i].component(k);
        for (direction k = 0; k < 6; ++k) c[9 + k] = Bb[i].component(k);
    }
    Info<< "Bundles: the last step's reaction read from " << t << nl;
}


void Foam::bundleCloud::write() const
{
    if (twoWay_)
    {
        writeCoupling();
    }
    if (!Pstream::master())
    {
        return;
    }
    const Time& runTime = mesh_.time();
    const fileName root(runTime.globalPath());
    const fileName name(dict_.lookupOrDefault<fileName>("file", "bundles.csv"));

    mkDir(root/runTime.timeName());
    {
        // every digit of a double: a restart's nodes are the uninterrupted
        // run's (at 10 digits the node's motion of a step, ~1e-6 m, came
        // back 1e-6 off and the sensors 5e-6)
        OFstream os(root/runTime.timeName()/name);
        os.precision(17);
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
