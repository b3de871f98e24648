/*---------------------------------------------------------------------------*\
  foamsmc: compression molding of SMC
-------------------------------------------------------------------------------
Class
    Foam::bundleContact

Description
    Contact between fiber bundles (model.md §5; paper section 3.2): the
    two segments whose axes are closer than the contact thickness D
    overlap (contactThickness: a flat tape's thickness; default 2R, the
    cylinders of the bundles' radius R), and the thin matrix film between
    two segments shears.

    In the overdamped, stiff-drag motion of bundleCloud a force f on a node
    moves it by M.f dt against the matrix, with the node's mobility
    M = Z^-1, Z half the drag resistance eta l [cPar p p + cPerp (I - p p)]
    of each segment at the node: the drag then sees exactly the opposite
    of the contact force (a single segment pushed at its centre), and
    contact conserves momentum. A force at the point s of a segment
    (s = 0 .. 1 from its first node) goes to the two nodes as (1 - s) and
    s: the point's mobility is (1 - s)^2 M_0 + s^2 M_1, and a pair's
    relative mobility M the sum of its two points'. Both contact laws are taken implicitly over the step,
    so neither limits it:

    - Normal, a linear penalty k against penetration, backward Euler: at
      the step's end each pair carries f = k delta, delta its overlap
      beyond its allowance, and the pairs' impulses lambda = f dt >= 0
      follow from a projected Gauss-Seidel over them all. A single pair's
      overlap from the flow falls to delta/(1 + beta), beta = k n.M.n dt.
      Without contactStiffness the penalty is rigid (beta -> infinity):
      overlaps are removed each step, the limit the stiff drag takes for
      the matrix too. A dense random stack squeezed between the molds is
      a jammed network against rigid contacts (its straight segments
      cannot bend over their crossings): the sweeps then end at their
      limit, the overlaps left growing step by step.

    - Tangential, lubrication (paper eq. for sigma_c): between segments
      whose surfaces are less than lubricationRange apart the film of
      thickness t = max(g, lubricationMinGap) over the crossing area
      d_a^2/|sin phi| (d_a = 2R; at most d_a l for near-parallel segments)
      carries f = -eta d_a^2/(|sin phi| t) dv_t, dv_t the relative
      tangential velocity. Implicitly dv_t falls to (I + c M)^-1.dv_t,
      c = eta d_a^2/(|sin phi| t): the minimum gap is the cap the paper
      puts on this stress, the implicit step needs none for stability.

    The pair forces are equal and opposite, so contact moves momentum
    between bundles and never creates any: the bundles' total drag on the
    matrix is unchanged by it.

    Parallel: every rank holds all bundles (bundleCloud). The lubrication
    and the sweeps take the pairs slab by slab across the population's
    longest direction, slabs 2 segment lengths and the reach wide: first
    the even slabs, then the odd ones, each slab's pairs in their sorted
    order. Two slabs of a phase share no node, so their order does not
    matter: each rank takes a run of a phase's slabs, and after the phase
    the ranks exchange the nodes they moved. Every rank so ends with the
    serial positions, to the last bit.

    Pairs: a uniform grid over the segments' bounding boxes (cells of half
    a segment across, the contact reach high), found once per step with a
    margin, O(n) for n segments at the density of a stack; candidates are
    segments of different bundles or of the same bundle not sharing a node.
    The pairs are sorted (first segment, then second), so a step's
    allowances are merged from the last step's in one pass. In parallel
    each rank finds the pairs of its share of first segments and the lists
    are joined in rank order: the serial list, on every rank.
    Overlaps a population starts with (a generated stack is drawn at random
    and interpenetrates) are tolerated but never deepen: a pair's allowance
    is the least overlap it has had, so the contact forbids any increase
    and an overlap the flow opens never closes again. Removing them at the
    start instead would move the nodes far from the stack as built, and
    removing them during the run would inject their forces into the matrix.

SourceFiles
    bundleContact.C

\*---------------------------------------------------------------------------*/

#ifndef bundleContact_H
#define bundleContact_H

#include "dictionary.H"
#include "pointField.H"
#include "labelPair.H"
#include "scalarField.H"
#include "symmTensorField.H"
#include "FixedList.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

class bundleContact
{
public:

    //- Closest points of two segments: parameters s, t along them (0 .. 1),
    //  the unit normal n from the second's point to the first's and the
    //  distance d between the axes (m)
    struct closest
    {
        scalar s;
        scalar t;
        vector n;
        scalar d;
    };

    //- The contact thickness D of bundleProperties (m): contactThickness,
    //  else twice bundleRadius (the bundles' cylinders)
    static scalar thickness(const dictionary& dict);

    //- Closest points of segments p0-p1 and q0-q1
    static closest between
    (
        const point& p0,
        const point& p1,
        const point& q0,
        const point& q1
    );

    //- Closest points of the segments A and B (node labels into x)
    static closest between
    (
        const pointField& x,
        const labelPair& A,
        const labelPair& B
    );


private:

    // Private data

        //- Bundle radius (m): the film's width d_a = 2R
        scalar R_;

        //- Contact thickness (m): axes D apart touch
        scalar D_;

        //- Penalty stiffness (N/m); <= 0: rigid
        scalar stiffness_;

        //- Lubrication between surfaces closer than range_ (m), sheared
        //  film at least minGap_ thick (m)
        bool lubrication_;
        scalar range_;
        scalar minGap_;

        //- Gauss-Seidel sweeps per step at most (normal contact and lengths
        //  alternately), until no correction is more than tolerance_
        //  (relative to D)
        label sweeps_;
        scalar tolerance_;

        //- Over-relaxation of each pair's impulse change in the sweeps
        //  (projected SOR, 0 < omega < 2; 1: Gauss-Seidel)
        scalar omega_;

        //- Candidate segment pairs of this step (sorted) and the overlap
        //  each may keep (m)
        List<labelPair> pairs_;
        scalarField allow_;

        //- Overlap each pair may keep (m): the least it has had since the
        //  population was read; pairs sorted
        List<labelPair> allowedPairs_;
        scalarField allowed_;

        //- The pairs in the order of the lubrication and the sweeps:
        //  phase f (even slabs, then odd) is order_[phaseStart_[f] ..
        //  phaseStart_[f + 1]), this rank's run of it mine_[f], and the
        //  nodes each rank's run moves phaseNodes_[f][rank]
        labelList order_;
        FixedList<label, 3> phaseStart_;
        FixedList<labelPair, 2> mine_;
        FixedList<labelListList, 2> phaseNodes_;

        //- Impulse of each pair this step (N s), the step (s) and the
        //  penalty's compliance over it, 1/(k dt) (m/(N s); 0 rigid)
        scalarField impulse_;
        scalar dt_;
        scalar compliance_;

        //- Last step: pairs in contact, pairs with an allowance, pairs
        //  overlapping by more than 10 % of D beyond it, the largest
        //  overlap beyond the allowance (relative to D), sum of the normal
        //  and of the lubrication forces' magnitudes (N)
        label contacts_;
        label tolerated_;
        label deep_;
        scalar overlap_;
        scalar normalForce_;
        scalar lubricationForce_;


    // Private Member Functions

        //- Apply the impulse J (N s) at the closest points c of the
        //  segments A (+J) and B (-J), shared by their nodes as 1 - s, s
        static void push
        (
            pointField& x,
            const labelPair& A,
            const labelPair& B,
            const closest& c,
            const List<symmTensor>& m,
            const vector& J
        );

        //- The phases of the pairs_ at x: slabs width wide (m) across the
        //  nodes' longest direction, and each rank's run of each phase
        void sweepOrder
        (
            const pointField& x,
            const List<labelPair>& segments,
            const scalar width
        );

        //- After phase f: the nodes the other ranks' pairs moved
        void exchange(pointField& x, const label f) const;

        //- Mobility of the point s of a segment (m/(N s))
        static symmTensor pointMobility
        (
            const labelPair& seg,
            const scalar s,
            const List<symmTensor>& m
        );


public:

    // Constructors

        //- From bundleProperties' entries (contactThickness,
        //  contactStiffness, lubrication, lubricationRange,
        //  lubricationMinGap, contactSweeps, contactTolerance,
        //  contactOverRelaxation) and the bundle radius R (m)
        bundleContact(const dictionary& dict, const scalar R);


    // Member Functions

        //- The candidate pairs at the node positions x
        void detect
        (
            const pointField& x,
            const List<labelPair>& segments
        );

        //- Lubrication of the close pairs over the step dt from x0 to x:
        //  their relative tangential motion falls implicitly. eta per
        //  segment (Pa s), m the node mobilities (m/(N s))
        void lubricate
        (
            const pointField& x0,
            pointField& x,
            const List<labelPair>& segments,
            const scalarField& eta,
            const List<symmTensor>& m,
            const scalar dt
        );

        //- Start the sweeps of a step of dt (s): no impulse yet
        void startSweeps(const scalar dt);

        //- One projected Gauss-Seidel sweep over the pairs' impulses,
        //  moving x, each correction over-relaxed by contactOverRelaxation
        //  (plain: by 1, the sweep that ends the step's over-relaxed ones);
        //  returns the largest correction relative to D
        scalar separate
        (
            pointField& x,
            const List<labelPair>& segments,
            const List<symmTensor>& m,
            const bool plain = false
        );

        //- Whether the sweeps are over-relaxed
        bool overRelaxed() const
        {
            return omega_ != 1;
        }

        //- The overlaps of the population at x are its allowances
        void tolerate(const pointField& x, const List<labelPair>& segments);

        //- Candidate pairs of the step
        label pairs() const
        {
            return pairs_.size();
        }

        //- Sweeps per step at most, and the overlap (relative to D) they
        //  stop at
        label sweeps() const
        {
            return sweeps_;
        }

        scalar tolerance() const
        {
            return tolerance_;
        }

        label contacts() const
        {
            return contacts_;
        }

        scalar maxOverlap() const
        {
            return overlap_;
        }

        //- Pairs still overlapping by their allowance
        label tolerated() const
        {
            return tolerated_;
        }

        //- Pairs overlapping by more than 10 % of D beyond their allowance
        label deep() const
        {
            return deep_;
        }

        scalar normalForce() const
        {
            return normalForce_;
        }

        scalar lubricationForce() const
        {
            return lubricationForce_;
        }

        //- Reset the step's statistics
        void clearStatistics()
        {
            contacts_ = 0;
            tolerated_ = 0;
            deep_ = 0;
            overlap_ = 0;
            normalForce_ = 0;
            lubricationForce_ = 0;
        }

        //- At the step's final positions: the statistics, and the
        //  allowances that shrank
        void finish(const pointField& x, const List<labelPair>& segments);
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
