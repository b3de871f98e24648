/*---------------------------------------------------------------------------*\
  foamsmc: compression molding of SMC
\*---------------------------------------------------------------------------*/

#include "bundleContact.H"
#include "rankShare.H"
#include "boundBox.H"
#include "DynamicList.H"
#include "Pstream.H"
#include <algorithm>

namespace
{
    // Uniform grid: origin, cell size, cells per direction
    struct grid
    {
        Foam::point o;
        Foam::vector h;
        Foam::Vector<Foam::label> N;

        Foam::label index(const Foam::point& p, const Foam::direction c) const
        {
            return Foam::min
            (
                Foam::max(Foam::label((p[c] - o[c])/h[c]), Foam::label(0)),
                N[c] - 1
            );
        }

        //- f(i, j, k, cell) for the cells from first to last
        template<class Visit>
        void each
        (
            const Foam::Vector<Foam::label>& first,
            const Foam::Vector<Foam::label>& last,
            const Visit& f
        ) const
        {
            for (Foam::label k = first.z(); k <= last.z(); ++k)
            for (Foam::label j = first.y(); j <= last.y(); ++j)
            for (Foam::label i = first.x(); i <= last.x(); ++i)
            {
                f(i, j, k, i + N.x()*(j + N.y()*k));
            }
        }
    };

    //- values[k] of the pairs from[k] at the pairs to (0 for the others);
    //  both lists sorted
    void carry
    (
        const Foam::List<Foam::labelPair>& from,
        const Foam::scalarField& values,
        const Foam::List<Foam::labelPair>& to,
        Foam::scalarField& out
    )
    {
        auto before = [](const Foam::labelPair& p, const Foam::labelPair& q)
        {
            return
                p.first() < q.first()
             || (p.first() == q.first() && p.second() < q.second());
        };
        out.setSize(to.size());
        out = 0;
        Foam::label k = 0;
        forAll(to, p)
        {
            while (k < from.size() && before(from[k], to[p])) ++k;
            if (k < from.size() && from[k] == to[p]) out[p] = values[k];
        }
    }

    //- The ranks' lists joined in rank order, on every rank
    template<class T>
    void join(Foam::List<T>& mine)
    {
        if (!Foam::Pstream::parRun()) return;
        Foam::List<Foam::List<T>> all(Foam::Pstream::nProcs());
        all[Foam::Pstream::myProcNo()].transfer(mine);
        Foam::Pstream::gatherList(all);
        Foam::Pstream::scatterList(all);
        Foam::label n = 0;
        for (const Foam::List<T>& l : all) n += l.size();
        mine.setSize(n);
        n = 0;
        for (const Foam::List<T>& l : all)
        {
            for (const T& v : l) mine[n++] = v;
        }
    }
}


// * * * * * * * * * * * * * Static Member Functions * * * * * * * * * * * * //

Foam::bundleContact::closest Foam::bundleContact::between
(
    const point& p0,
    const point& p1,
    const point& q0,
    const point& q1
)
{
    // Ericson, Real-Time Collision Detection (2005), 5.1.9: minimise
    // |p0 + s d1 - q0 - t d2| over the unit square, clamping s then t
    const vector d1(p1 - p0), d2(q1 - q0), r(p0 - q0);
    const scalar a = d1 & d1, e = d2 & d2, f = d2 & r;
    const scalar tiny = 1e-30;
    scalar s = 0, t = 0;
    if (a > tiny || e > tiny)
    {
        if (a <= tiny)
        {
            t = min(max(f/e, scalar(0)), scalar(1));
        }
        else
        {
            const scalar c = d1 & r;
            if (e <= tiny)
            {
                s = min(max(-c/a, scalar(0)), scalar(1));
            }
            else
            {
                const scalar b = d1 & d2, den = a*e - b*b;
                // parallel segments (den = 0): any s, take 0
                s = den > tiny*a*e ? min(max((b*f - c*e)/den, scalar(0)), scalar(1)) : 0;
                t = (b*s + f)/e;
                if (t < 0)
                {
                    t = 0;
                    s = min(max(-c/a, scalar(0)), scalar(1));
                }
                else if (t > 1)
                {
                    t = 1;
                    s = min(max((b - c)/a, scalar(0)), scalar(1));
                }
            }
        }
    }
    const vector gap((p0 + s*d1) - (q0 + t*d2));
    const scalar d = mag(gap);
    vector n;
    if (d > 1e-12*(sqrt(a) + sqrt(e)))
    {
        n = gap/d;
    }
    else
    {
        // axes intersect: across both, upwards (stacked sheets)
        n = d1 ^ d2;
        const scalar mn = mag(n);
        n = mn > tiny ? n/mn : vector(0, 0, 1);
        if (n.z() < 0) n = -n;
    }
    return closest{s, t, n, d};
}


Foam::bundleContact::closest Foam::bundleContact::between
(
    const pointField& x,
    const labelPair& A,
    const labelPair& B
)
{
    return between(x[A.first()], x[A.second()], x[B.first()], x[B.second()]);
}


Foam::symmTensor Foam::bundleContact::pointMobility
(
    const labelPair& seg,
    const scalar s,
    const List<symmTensor>& m
)
{
    return sqr(1 - s)*m[seg.first()] + sqr(s)*m[seg.second()];
}


void Foam::bundleContact::push
(
    pointField& x,
    const labelPair& A,
    const labelPair& B,
    const closest& c,
    const List<symmTensor>& m,
    const vector& J
)
{
    x[A.first()] += (1 - c.s)*(m[A.first()] & J);
    x[A.second()] += c.s*(m[A.second()] & J);
    x[B.first()] -= (1 - c.t)*(m[B.first()] & J);
    x[B.second()] -= c.t*(m[B.second()] & J);
}


Foam::scalar Foam::bundleContact::thickness(const dictionary& dict)
{
    return dict.lookupOrDefault<scalar>
    (
        "contactThickness",
        2*dict.lookupOrDefault<scalar>("bundleRadius", 0)
    );
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::bundleContact::bundleContact(const dictionary& dict, const scalar R)
:
    R_(R),
    D_(thickness(dict)),
    stiffness_(dict.lookupOrDefault<scalar>("contactStiffness", 0)),
    lubrication_(dict.lookupOrDefault<bool>("lubrication", true)),
    range_(dict.lookupOrDefault<scalar>("lubricationRange", R)),
    minGap_(dict.lookupOrDefault<scalar>("lubricationMinGap", 0.1*R)),
    sweeps_(dict.lookupOrDefault<label>("contactSweeps", 20)),
    tolerance_(dict.lookupOrDefault<scalar>("contactTolerance", 0.01)),
    omega_(dict.lookupOrDefault<scalar>("contactOverRelaxation", 1)),
    phaseStart_(label(0)),
    mine_(labelPair(0, 0)),
    dt_(0),
    compliance_(0),
    contacts_(0),
    tolerated_(0),
    deep_(0),
    overlap_(0),
    normalForce_(0),
    lubricationForce_(0)
{
    if (R_ <= 0 || D_ <= 0)
    {
        FatalIOErrorInFunction(dict)
            << "contact needs bundleRadius > 0 and contactThickness > 0 (m),"
            << " got " << R_ << " and " << D_ << exit(FatalIOError);
    }
    if (minGap_ <= 0 || range_ < 0 || sweeps_ < 1 || omega_ <= 0 || omega_ >= 2)
    {
        FatalIOErrorInFunction(dict)
            << "expected lubricationMinGap > 0, lubricationRange >= 0, "
            << "contactSweeps >= 1 and 0 < contactOverRelaxation < 2"
            << exit(FatalIOError);
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::bundleContact::detect
(
    const pointField& x,
    const List<labelPair>& segments
)
{
    pairs_.clear();
    allow_.clear();
    order_.clear();
    phaseStart_ = 0;
    mine_ = labelPair(0, 0);
    for (labelListList& nodes : phaseNodes_) nodes.clear();
    const label n = segments.size();
    if (n < 2) return;

    // Two segments are candidates when their axes are within reach: the
    // contact, the lubrication film and a margin for the step's sweeps
    const scalar reach = D_ + (lubrication_ ? range_ : 0) + 0.5*R_;

    // Bounding boxes grown by reach/2: two overlap iff the segments may be
    // within reach
    pointField lo(n), hi(n);
    scalar longest = 0;
    forAll(segments, j)
    {
        const point& a = x[segments[j].first()];
        const point& b = x[segments[j].second()];
        lo[j] = min(a, b) - vector::one*0.5*reach;
        hi[j] = max(a, b) + vector::one*0.5*reach;
        longest = max(longest, mag(b - a));
    }
    const boundBox bb(x, false);

    // Cells half a segment across and the reach high (a planar stack's
    // segments lie in one or two layers), fewer if that would be many more
    // cells than segments
    vector h(0.5*longest, 0.5*longest, reach);
    h = max(h, vector::one*reach);
    Vector<label> N;
    for (direction c = 0; c < 3; ++c)
    {
        N[c] = max(label(bb.span()[c]/h[c]) + 1, 1);
    }
    while (scalar(N.x())*N.y()*N.z() > 8.0*n + 1000)
    {
        h *= 1.25;
        for (direction c = 0; c < 3; ++c)
        {
            N[c] = max(label(bb.span()[c]/h[c]) + 1, 1);
        }
    }
    const point o(bb.min() - vector::one*0.5*reach);
    const grid cells{o, h, N};

    // Compressed rows: the segments whose boxes touch each cell, in four
    // groups by whether the box starts in the cell's column in x and in y
    // (bit 1, bit 2): group g of cell c is members[count[4 c + g] ..
    // count[4 c + g + 1]), ascending
    labelList count(4*N.x()*N.y()*N.z() + 1, 0);
    List<Vector<label>> first(n), last(n);
    auto group = [&](const label j, const label i, const label jj)
    {
        return (i == first[j].x() ? 1 : 0) + (jj == first[j].y() ? 2 : 0);
    };
    for (label j = 0; j < n; ++j)
    {
        for (direction c = 0; c < 3; ++c)
        {
            first[j][c] = cells.index(lo[j], c);
            last[j][c] = cells.index(hi[j], c);
        }
        cells.each
        (
            first[j], last[j],
            [&](label i, label jj, label, label cell)
            {
                ++count[4*cell + group(j, i, jj) + 1];
            }
        );
    }
    for (label c = 1; c < count.size(); ++c)
    {
        count[c] += count[c - 1];
    }
    labelList members(count.last());
    labelList next(count);
    for (label j = 0; j < n; ++j)
    {
        cells.each
        (
            first[j], last[j],
            [&](label i, label jj, label, label cell)
            {
                members[next[4*cell + group(j, i, jj)]++] = j;
            }
        );
    }

    // Each pair once: in the cell holding the lower corner of the overlap
    // of their boxes, the cell max(first[a], first[b]) (index is monotone).
    // In a cell past a's first in x (or y) that needs b's box to start
    // there in x (y): only those groups are looked at, most members of a
    // cell meet a in another cell. Each rank the pairs of its share of
    // first segments, by the members of their cells (what the scan visits)
    scalarList visits(n, Zero);
    for (label j = 0; j < n; ++j)
    {
        cells.each
        (
            first[j], last[j],
            [&](label, label, label, label cell)
            {
                visits[j] += count[4*cell + 4] - count[4*cell];
            }
        );
    }
    const labelPair mine(rankShare(visits));
    DynamicList<labelPair> found(4*(mine.second() - mine.first()));
    const scalar reach2 = sqr(reach);
    for (label a = mine.first(); a < mine.second(); ++a)
    {
        const labelPair& A = segments[a];
        const Vector<label>& firstA = first[a];
        const label from = found.size();
        auto candidates = [&](label i, label jj, label k, label cell)
        {
            const label needs =
                (i > firstA.x() ? 1 : 0) + (jj > firstA.y() ? 2 : 0);
            for (label g = needs; g < 4; ++g)
            {
                if ((g & needs) != needs) continue;

                // members in ascending order: the pairs b > a are at the end
                const label e0 = count[4*cell + g];
                for (label e = count[4*cell + g + 1] - 1; e >= e0; --e)
                {
                    const label b = members[e];
                    if (b <= a) break;
                    if (max(firstA.z(), first[b].z()) != k) continue;
                    if
                    (
                        lo[b].x() > hi[a].x() || lo[a].x() > hi[b].x()
                     || lo[b].y() > hi[a].y() || lo[a].y() > hi[b].y()
                     || lo[b].z() > hi[a].z() || lo[a].z() > hi[b].z()
                    )
                    {
                        continue;
                    }
                    const labelPair& B = segments[b];
                    if
                    (
                        A.first() == B.first() || A.first() == B.second()
                     || A.second() == B.first() || A.second() == B.second()
                    )
                    {
                        continue;               // neighbours in a chain
                    }
                    if (sqr(between(x, A, B).d) < reach2)
                    {
                        found.append(labelPair(a, b));
                    }
                }
            }
        };
        cells.each(first[a], last[a], candidates);
        std::sort
        (
            found.begin() + from,
            found.end(),
            [](const labelPair& p, const labelPair& q)
            {
                return p.second() < q.second();
            }
        );
    }
    pairs_.transfer(found);
    join(pairs_);

    // The allowances of this step's pairs
    carry(allowedPairs_, allowed_, pairs_, allow_);

    // A pair's nodes lie within the lengths of its segments and the reach
    sweepOrder(x, segments, 2*longest + reach + R_);
}


void Foam::bundleContact::sweepOrder
(
    const pointField& x,
    const List<labelPair>& segments,
    const scalar width
)
{
    // Slabs across the longest direction of the nodes' box; a pair in the
    // slab of the least coordinate of its nodes
    const boundBox bb(x, false);
    const vector span(bb.span());
    const direction dir =
        span.x() >= span.y() && span.x() >= span.z() ? 0
      : span.y() >= span.z() ? 1 : 2;
    const label nSlabs = max(label(span[dir]/width) + 1, 1);
    const label nPairs = pairs_.size();
    labelList slab(nPairs);
    labelList size(nSlabs, 0);
    forAll(pairs_, p)
    {
        const labelPair& A = segments[pairs_[p].first()];
        const labelPair& B = segments[pairs_[p].second()];
        const scalar low = min
        (
            min(x[A.first()][dir], x[A.second()][dir]),
            min(x[B.first()][dir], x[B.second()][dir])
        );
        slab[p] = min(label((low - bb.min()[dir])/width), nSlabs - 1);
        ++size[slab[p]];
    }

    // Even slabs, then odd, each slab's pairs ascending (a counting sort)
    labelList begin(nSlabs);
    label k = 0;
    for (label f = 0; f < 2; ++f)
    {
        phaseStart_[f] = k;
        for (label s = f; s < nSlabs; s += 2)
        {
            begin[s] = k;
            k += size[s];
        }
    }
    phaseStart_[2] = k;
    order_.setSize(nPairs);
    {
        labelList next(begin);
        forAll(pairs_, p)
        {
            order_[next[slab[p]]++] = p;
        }
    }

    // Each rank a run of whole slabs, about its share of the phase's pairs
    // (rankShare of the slabs' sizes); the nodes each run moves (a node is
    // in the pairs of one slab of a phase at most)
    const label nProcs = Pstream::nProcs();
    labelList owner(x.size());
    for (label f = 0; f < 2; ++f)
    {
        scalarList pairsOf((nSlabs - f + 1)/2);
        forAll(pairsOf, i)
        {
            pairsOf[i] = size[f + 2*i];
        }
        // where the phase's slab i starts in order_ (its end past the last)
        auto at = [&](const label i)
        {
            return i < pairsOf.size() ? begin[f + 2*i] : phaseStart_[f + 1];
        };
        labelList from(nProcs + 1, phaseStart_[f + 1]);
        for (label q = 0; q < nProcs; ++q)
        {
            from[q] = at(rankShare(pairsOf, q).first());
        }
        const label me = Pstream::myProcNo();
        mine_[f] = labelPair(from[me], from[me + 1]);

        owner = -1;
        labelList count(nProcs, 0);
        for (label q = 0; q < nProcs; ++q)
        {
            for (label i = from[q]; i < from[q + 1]; ++i)
            {
                const labelPair& A = segments[pairs_[order_[i]].first()];
                const labelPair& B = segments[pairs_[order_[i]].second()];
                const label nodes[4] =
                    {A.first(), A.second(), B.first(), B.second()};
                for (const label node : nodes)
                {
                    if (owner[node] < 0) ++count[q];
                    owner[node] = q;
                }
            }
        }
        phaseNodes_[f].setSize(nProcs);
        forAll(count, q)
        {
            phaseNodes_[f][q].setSize(count[q]);
            count[q] = 0;
        }
        forAll(owner, node)
        {
            if (owner[node] >= 0)
            {
                phaseNodes_[f][owner[node]][count[owner[node]]++] = node;
            }
        }
    }
}


void Foam::bundleContact::exchange(pointField& x, const label f) const
{
    if (!Pstream::parRun() || phaseNodes_[f].size() != Pstream::nProcs())
    {
        return;
    }
    const label me = Pstream::myProcNo();
    List<pointField> moved(Pstream::nProcs());
    moved[me] = pointField(UIndirectList<point>(x, phaseNodes_[f][me]));
    Pstream::gatherList(moved);
    Pstream::scatterList(moved);
    forAll(moved, proc)
    {
        if (proc != me)
        {
            UIndirectList<point>(x, phaseNodes_[f][proc]) = moved[proc];
        }
    }
}


void Foam::bundleContact::lubricate
(
    const pointField& x0,
    pointField& x,
    const List<labelPair>& segments,
    const scalarField& eta,
    const List<symmTensor>& m,
    const scalar dt
)
{
    if (!lubrication_ || dt <= 0) return;

    // Pair by pair (Gauss-Seidel): the film's impulse (force dt) of each
    // close pair, applied before the next pair is looked at
    const scalar da = 2*R_;
    auto film = [&](const label p)
    {
        const labelPair& A = segments[pairs_[p].first()];
        const labelPair& B = segments[pairs_[p].second()];
        const closest c(between(x, A, B));
        const scalar g = c.d - D_;
        if (g >= range_) return;

        // relative tangential velocity of the two points over the step
        const vector va
        (
            ((1 - c.s)*(x[A.first()] - x0[A.first()])
           + c.s*(x[A.second()] - x0[A.second()]))/dt
        );
        const vector vb
        (
            ((1 - c.t)*(x[B.first()] - x0[B.first()])
           + c.t*(x[B.second()] - x0[B.second()]))/dt
        );
        vector w(va - vb);
        w -= (w & c.n)*c.n;

        // film over the crossing area d_a^2/|sin phi|, at most d_a l
        const vector pa(x[A.second()] - x[A.first()]);
        const vector pb(x[B.second()] - x[B.first()]);
        const scalar la = mag(pa), lb = mag(pb);
        const scalar sinPhi = mag(pa ^ pb)/max(la*lb, VSMALL);
        const scalar area = min(sqr(da)/max(sinPhi, VSMALL), da*min(la, lb));
        const scalar c0 =
            0.5*(eta[pairs_[p].first()] + eta[pairs_[p].second()])
           *area/max(g, minGap_);

        // relative velocity after: (I + c M)^-1 w, M the pair's mobility
        const symmTensor M(pointMobility(A, c.s, m) + pointMobility(B, c.t, m));
        const vector J(-c0*dt*(inv(symmTensor::I + c0*M) & w));
        lubricationForce_ += mag(J)/dt;
        push(x, A, B, c, m, J);
    };
    for (label f = 0; f < 2; ++f)
    {
        for (label k = mine_[f].first(); k < mine_[f].second(); ++k)
        {
            film(order_[k]);
        }
        exchange(x, f);
    }
}


void Foam::bundleContact::startSweeps(const scalar dt)
{
    // No impulse yet; the penalty's compliance over the step (m/(N s)): an
    // impulse lambda leaves the overlap lambda/(k dt) beyond the allowance
    dt_ = dt;
    compliance_ = stiffness_ > 0 && dt > 0 ? 1/(stiffness_*dt) : 0;
    impulse_.setSize(pairs_.size());
    impulse_ = 0;
}


Foam::scalar Foam::bundleContact::separate
(
    pointField& x,
    const List<labelPair>& segments,
    const List<symmTensor>& m,
    const bool plain
)
{
    const scalar omega = plain ? 1 : omega_;

    // Pair by pair (projected Gauss-Seidel, the change over-relaxed by
    // omega): the change of the pair's impulse this step that leaves it the
    // overlap its impulse allows (none beyond the allowance when rigid),
    // the impulse kept >= 0 (a
    // contact pushes, never pulls), applied before the next pair is looked
    // at. Changes below a thousandth of the tolerance are left: corrections
    // at round-off would keep every pair moving
    const scalar slack = 1e-3*tolerance_*D_;
    scalar worst = 0;
    auto correct = [&](const label p)
    {
        const labelPair& A = segments[pairs_[p].first()];
        const labelPair& B = segments[pairs_[p].second()];
        const closest c(between(x, A, B));
        const scalar excess =
            D_ - c.d - allow_[p] - compliance_*impulse_[p];
        if (excess <= slack && impulse_[p] <= 0) return;
        const scalar mob =
            c.n & (pointMobility(A, c.s, m) + pointMobility(B, c.t, m)) & c.n;
        const scalar change =
            max(omega*excess/(mob + compliance_), -impulse_[p]);
        const scalar move = mag(change)*(mob + compliance_);
        if (move <= slack) return;
        worst = max(worst, move/D_);
        impulse_[p] += change;
        push(x, A, B, c, m, change*c.n);
    };
    for (label f = 0; f < 2; ++f)
    {
        for (label k = mine_[f].first(); k < mine_[f].second(); ++k)
        {
            correct(order_[k]);
        }
        exchange(x, f);
    }
    reduce(worst, maxOp<scalar>());
    return worst;
}


void Foam::bundleContact::tolerate
(
    const pointField& x,
    const List<labelPair>& segments
)
{
    DynamicList<labelPair> kept;
    DynamicList<scalar> delta;
    forAll(pairs_, p)
    {
        const labelPair& A = segments[pairs_[p].first()];
        const labelPair& B = segments[pairs_[p].second()];
        const scalar d = D_ - between(x, A, B).d;
        allow_[p] = max(d, scalar(0));
        if (d > 0)
        {
            kept.append(pairs_[p]);
            delta.append(d);
        }
    }
    allowedPairs_.transfer(kept);
    allowed_.transfer(delta);
    tolerated_ = allowedPairs_.size();
}


void Foam::bundleContact::finish
(
    const pointField& x,
    const List<labelPair>& segments
)
{
    // Touching: within a part in 1e6 of D (a removed overlap); an
    // allowance shrinks to the overlap left, and goes once it is open
    // (a pair out of the candidates has opened by more than the margin).
    // Each rank looks at its share of the pairs
    const labelPair mine(rankShare(pairs_.size()));
    DynamicList<labelPair> kept;
    DynamicList<scalar> left;
    contacts_ = 0;
    deep_ = 0;
    overlap_ = 0;
    for (label p = mine.first(); p < mine.second(); ++p)
    {
        const labelPair& A = segments[pairs_[p].first()];
        const labelPair& B = segments[pairs_[p].second()];
        const scalar delta = D_ - between(x, A, B).d;
        if (delta > -1e-6*D_)
        {
            ++contacts_;
        }
        const scalar allowed = allow_[p];
        overlap_ = max(overlap_, (delta - allowed)/D_);
        if (delta - allowed > 0.1*D_)
        {
            ++deep_;
        }
        if (allowed > 0 && delta > 0)
        {
            kept.append(pairs_[p]);
            left.append(min(allowed, delta));
        }
    }
    // (a pair's impulse is on the rank that swept it)
    for (label f = 0; f < 2 && dt_ > 0; ++f)
    {
        for (label k = mine_[f].first(); k < mine_[f].second(); ++k)
        {
            normalForce_ += impulse_[order_[k]]/dt_;
        }
    }
    allowedPairs_.transfer(kept);
    allowed_.transfer(left);
    join(allowedPairs_);
    join(allowed_);
    tolerated_ = allowedPairs_.size();
    if (Pstream::parRun())
    {
        reduce(contacts_, sumOp<label>());
        reduce(deep_, sumOp<label>());
        reduce(overlap_, maxOp<scalar>());
        reduce(normalForce_, sumOp<scalar>());
        reduce(lubricationForce_, sumOp<scalar>());
    }
}


// ************************************************************************* //
