/*---------------------------------------------------------------------------*\
  foamsmc: compression molding of SMC
-------------------------------------------------------------------------------
Class
    Foam::bundleCloud

Description
    Fiber bundles as chains of straight, inextensible segments carried by the
    SMC (model.md §5; paper section 3.2), read from constant/bundles.csv
    (foamsmc build-case) or from <time>/bundles.csv on a restart.

    Motion: the overdamped, stiff-drag limit. Every node moves with the
    matrix velocity at its position (second-order Runge-Kutta in a flow
    frozen over the step), then each chain is projected back onto its
    segment lengths (Newton on the link multipliers, tridiagonal). A
    straight chain in a linear flow then rotates as
    pdot = (I - p p).L.p (Jeffery with xi = 1), which is what point drag at
    the segment centres gives whatever the two resistances (model.md §5).

    Matrix velocity at a point: Gaussian-weighted moving least squares over
    the cells within the search radius r (weights alpha_i V_i
    exp(-|d|^2/(2 (r/2)^2)), value and gradient fitted) around every cell
    centre, evaluated at the point from the nearest centre's fit,
    a + (x - C).grad(U): a linear velocity field is reproduced exactly on
    any mesh, also near walls where the neighbourhood is one-sided, and the
    least squares are done once per cell instead of once per node. The radius is the
    largest of the segment length and 1.5 cell sizes (radius in
    bundleProperties overrides it); a point with no SMC cell in reach
    doubles its radius.

    Drag on segment j: F_j = eta l_j [cPar p p + cPerp (I - p p)].(u_j - v_j),
    u_j the matrix velocity at the segment centre, v_j the segment's own,
    eta the Gaussian-weighted matrix viscosity at its nodes' nearest cell
    centres; slender-body coefficients cPar = 2 pi/(ln 2r - 0.807),
    cPerp = 4 pi/(ln 2r + 0.193). In the stiff-drag limit the drag is the
    force that keeps a chain inextensible against the matrix (tension in a
    stretching flow).

    Two-way coupling (coupling twoWay, the default): the reaction -F_j acts
    on the matrix, half from each node's nearest cell centre, spread over
    the cells around it with the same Gaussian weights (normalised, so the
    matrix receives exactly the opposite of the total drag; the weights are
    between cell centres, once per step, not per segment). reaction()
    gives it for the next step: F + div(B:D(U) - B:D(U^n)), the drag of the
    flow the bundles moved through plus what the flow's change since then
    changes in their tension. B = sum_j w_ij eta_j l_j cPar L_j^2/12
    p_j p_j p_j p_j/V_i is the bundles' own fourth moment (L_j the bundle's
    length; the tension of a rigid rod in extension averaged along it).
    It is taken within the outer iterations with both-sides diffusion
    stabilisation, diagonal, each direction a the Gershgorin bound
    sum_b T_ab of T = sum_j w_ij eta_j l_j cPar L_j^2/12 |p_j p_j|/V_i
    (which bounds B: (p.grad(u).p)^2 <= |grad(u).p|^2), times
    stabilisation (1 + stabilisationIsotropic). A segment that the molds or contact
    moved keeps the implicit -K (U - U^n), K_i = sum_j w_ij eta_j l_j
    cPar/V_i: held by them, it does not follow the flow.

    Contact (contact yes in bundleProperties): bundleContact, a normal
    penalty against penetration and lubrication across the matrix film
    between close segments, after the matrix has moved the nodes; the
    drag then sees the bundles' own motion, contact included, so contact
    forces reach the matrix through it.

    Parallel: every rank holds all bundles; each sums its own cells'
    contributions to the least-squares sums (a global sum), moves its share
    of the bundles through the flow (each chain on its own) and takes its
    share's drag; the shares' nodes are gathered on every rank and the
    drag's sums at the centres summed over the ranks. Contact splits its
    pairs between the ranks (bundleContact). So bundles cross processor
    boundaries freely and a decomposed run moves them as the serial one
    does.

    The cell centres' neighbourhoods (the fits, the reaction's weights) come
    from an indexedOctree, O(N log N) for N cells, kept as Verlet lists:
    every centre remembers the cells within radius + skin of where it was,
    and is searched again only once it (or the closing mesh) has moved by
    more than skin/2. A node finds its nearest centre by a walk from the
    last one over the centres within twice the largest distance of a
    cell's points from its centre (the octree where the walk ends farther
    than that: a first step, a node out of the mesh).

SourceFiles
    bundleCloud.C

\*---------------------------------------------------------------------------*/

#ifndef bundleCloud_H
#define bundleCloud_H

#include "fvMesh.H"
#include "volFields.H"
#include "IOdictionary.H"
#include "fvMatricesFwd.H"
#include "indexedOctree.H"
#include "treeDataPoint.H"
#include "bundleContact.H"
#include "FixedList.H"
#include "fourthMoment.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

class bundleCloud
{
    // Private data

        const fvMesh& mesh_;

        //- constant/bundleProperties
        IOdictionary dict_;

        //- Node positions (m)
        pointField x_;

        //- Bundle b's nodes are x_[start_[b]] .. x_[start_[b+1] - 1]
        labelList start_;

        //- Sheet each bundle starts in and its tag (build-case)
        labelList sheet_;
        labelList tagged_;

        //- Segment end nodes and rest lengths (m)
        List<labelPair> segments_;
        scalarField rest_;

        //- Rest length of each segment's bundle (m)
        scalarField length_;

        //- Slender-body drag coefficients along and across a segment
        scalar cPar_;
        scalar cPerp_;

        //- Search radius (m) and the farthest a cell's points are from its
        //  centre (m; the nearest centre of a point in the mesh is closer)
        scalar radius_;
        scalar cellReach_;

        //- Drag of each segment in the last step (N) and its power
        //  F_j.(u_j - v_j) summed over the segments (W)
        vectorField drag_;
        scalar power_;

        //- Reaction on the matrix: the drag's reaction per unit volume
        //  (N/m^3) and the implicit coefficient of the segments the molds
        //  or contact held (kg/m^3/s) per cell
        bool twoWay_;
        vectorField reactionF_;
        scalarField reactionK_;

        //- The bundles' stretching resistance per cell: the fourth moment
        //  B = sum w eta cPar l L^2/12 p p p p/V of the segments around (a
        //  rigid rod's tension in extension; Pa s), the same sum of
        //  |p p| (component by component), B's stress B:D in the flow the
        //  bundles moved through (Pa), and the both-sides diffusion's
        //  factor and margin
        List<fourthMoment> moment_;
        symmTensorField stiffness_;
        symmTensorField stress0_;
        scalar stabilisation_;
        scalar stabilisationIsotropic_;
        scalar stabilisationAcross_;

        //- Matrix viscosity at the segments of the last step (Pa s)
        scalarField eta_;

        //- Gaussian weights between the cell centres of all ranks and this
        //  rank's cells: those of centre m are kernelCells_[kernelOffset_[m]
        //  .. kernelOffset_[m+1]) with weight kernelWeights_ (zero outside
        //  the radius), summed over all ranks W_
        labelList kernelOffset_;
        labelList kernelCells_;
        scalarField kernelWeights_;
        scalarField W_;

        //- Contact between bundles (null without)
        autoPtr<bundleContact> contact_;

        //- CPU seconds spent in move()
        scalar cpuTime_;

        //- Verlet lists: candidate cells (within radius + skin) of a point
        //  set, where the points were and the mesh's z span then
        struct neighbourList
        {
            labelListList cells;
            pointField at;
            scalar span = -1;
        };

        //- Skin of the lists (m)
        scalar skin_;
        mutable neighbourList cellList_;

        //- Nearest cell centre of each node at its last sampling
        mutable labelList last_;

        //- Searches of the octree (points re-listed, nodes' nearest centres
        //  found afresh) and list uses or walks so far
        //  (counted in scalars: a long run exceeds a 32-bit label)
        mutable scalar searches_;
        mutable scalar reuses_;


        //- CPU seconds in move(): sampling the matrix velocity, restoring
        //  the lengths, contact, drag and reaction
        FixedList<scalar, 4> split_;

        //- CPU seconds in contact (contactSplit()), the last step's sweeps
        //  and its last sweep's largest correction (relative to the
        //  contact thickness)
        FixedList<scalar, 4> contactSplit_;
        label sweeps_;
        scalar sweepResidual_;


    // Private Member Functions

        //- Read the nodes of a bundles.csv (bundle,node,x,y,z,sheet,tagged)
        void read(const fileName& file);

        //- Segment list and rest lengths from the nodes as read
        void setSegments();

        //- Moving least squares of the matrix velocity around the points
        //  (alpha-weighted Gaussian weights over this rank's cells in reach,
        //  summed over all ranks): value a and gradient g = grad(U) there,
        //  set at the points which only (the same on every rank)
        void fit
        (
            const volVectorField& U,
            const volScalarField& alpha,
            const pointField& pts,
            const labelList& which,
            neighbourList& list,
            vectorField& a,
            tensorField& g
        ) const;

        //- The fits of the matrix velocity at the cell centres of all ranks
        //  (so every rank evaluates every point alike), made where a point
        //  needs one: centres C, value a and gradient g, fitted or not yet
        struct cellFits
        {
            pointField C;
            vectorField a;
            tensorField g;
            boolList fitted;

            //- The centres within 2 cellReach_ of each
            labelListList around;
        };

        //- The centres of all ranks and those around each, nothing fitted
        cellFits fitCells() const;

        //- The nearest centre of each point, by a walk from its last
        void walk
        (
            const cellFits& fits,
            const pointField& q,
            labelList& nearest
        ) const;

        //- Matrix velocity at the points: the fit of the nearest cell centre
        //  evaluated there, a + (x - C).g, exact in a linear flow. Fits the
        //  centres any rank's points need (collective)
        tmp<vectorField> sample
        (
            const volVectorField& U,
            const volScalarField& alpha,
            cellFits& fits,
            const pointField& pts,
            labelList& nearest
        ) const;

        //- The cell centres of all ranks, in the empty directions' mid-plane
        tmp<pointField> globalCentres() const;

        //- Bring the Verlet list of the (in-plane) points q among the
        //  centres up to date: the centres within radius + skin
        void update
        (
            const pointField& q,
            neighbourList& list,
            const pointField& centres
        ) const;

        //- Restore the segment lengths of the bundles [first, last) (all
        //  by default); returns the largest relative error
        scalar project(pointField& x) const;
        scalar project(pointField& x, const labelPair& bundles) const;

        //- Every rank's share (rankShare) of the nodes x and of their
        //  nearest centres, from that rank, on every rank
        void gatherShares(pointField& x, labelList& nearest) const;

        //- Octree of the points (null without points)
        static autoPtr<indexedOctree<treeDataPoint>> tree
        (
            const pointField& points
        );

        //- The points seen in the mesh's mid-plane along the directions the
        //  mesh does not resolve (empty)
        tmp<pointField> inPlane(const pointField& pts) const;

        //- Gaussian weights between the cell centres of all ranks and this
        //  rank's cells, and the matrix viscosity of the segments: the
        //  weighted means at their nodes' nearest centres
        void weigh
        (
            const pointField& centres,
            const labelList& nearest,
            const volScalarField& alpha,
            const volScalarField& mu
        );

        //- Drag of the segments [first, last) from their velocities
        //  relative to the matrix (the others' drag zero); with twoWay its
        //  reaction, the bundles' stretching moment and the held segments'
        //  implicit coefficient, from the nodes' nearest centres summed
        //  over the ranks and spread with weigh()'s weights
        void react
        (
            const labelPair& segments,
            const vectorField& uRel,
            const List<symmTensor>& R,
            const vectorField& p,
            const labelList& nearest,
            const boolList& held
        );

        //- Where the nodes may be in z: between the molds (the mesh's z
        //  range), a bundle radius away
        Pair<scalar> moldRange() const;

        //- Keep the nodes within the z range of moldRange()
        void keepBetweenMolds(pointField& x, const Pair<scalar>& z) const;

        //- Drag resistance of a segment along p per viscosity and length:
        //  cPar p p + cPerp (I - p p)
        symmTensor resistance(const vector& p) const;

        //- Mobility of each node against the matrix (m/(N s)): the
        //  inverse of half the drag resistance of its segments at x
        List<symmTensor> nodeMobility(const pointField& x) const;

        //- Write and read the last step's reaction (fields bundleF, bundleK,
        //  bundleT, bundleStress0, bundleBa, bundleBb of the time), so a
        //  restart continues the coupling
        void writeCoupling() const;
        void readCoupling();

        //- Contact over the step from x_ to x: lubrication, then the
        //  normal penalty alternating with the lengths
        void touch
        (
            pointField& x,
            const scalar dt,
            const Pair<scalar>& molds
        );


public:

    //- Class name and debug switch
    ClassName("bundleCloud");


    // Constructors

        //- Read bundleProperties and the bundles of the current time (or
        //  of constant/ when the time has none)
        explicit bundleCloud(const fvMesh& mesh);


    // Member Functions

        //- Number of bundles and nodes
        label size() const
        {
            return start_.size() - 1;
        }

        const pointField& nodes() const
        {
            return x_;
        }

        //- Largest |l/l0 - 1| over all segments
        scalar lengthError() const;

        //- Move the bundles over dt with the matrix velocity U of the SMC
        //  (alpha its phase fraction); keep them between zMin and zMax
        void move
        (
            const volVectorField& U,
            const volScalarField& alpha,
            const volScalarField& mu,
            const scalar dt
        );

        //- Sum of the segments' drag of the last step (N)
        vector totalDrag() const;

        //- Power of the drag of the last step, sum F_j.(u_j - v_j) (W): the
        //  matrix's work the bundles dissipate
        scalar power() const
        {
            return power_;
        }

        //- Whether the drag acts back on the matrix
        bool twoWay() const
        {
            return twoWay_;
        }

        //- The bundles' stretching stress for the velocity gradient gradU
        //  ((gradU)_ij = dU_j/dx_i): B:D with the bundles' own fourth
        //  moment B (isotropic part included: the drag has it, and the
        //  compacting SMC's pressure does not take it up; without it the
        //  force oscillates from step to step)
        tmp<volSymmTensorField> stress(const volTensorField& gradU) const;

        //- Momentum source of the bundles on the matrix for the coming
        //  step (zero when one-way), gradU = fvc::grad(U) of the iterate:
        //  F + div(stress(gradU) - stress0) + both-sides diffusion
        tmp<fvVectorMatrix> reaction
        (
            const volVectorField& U,
            const volTensorField& gradU
        ) const;

        //- Total force of reaction() at U = U.oldTime() (N): the opposite
        //  of totalDrag() where the bundles lie in the SMC
        vector totalReaction() const;

        //- Contact of the last step: pairs touching, largest overlap
        //  beyond a pair's allowance relative to the contact thickness,
        //  sum of the normal and of the lubrication forces' magnitudes
        //  (N); zero without contact
        label contacts() const
        {
            return contact_.valid() ? contact_->contacts() : 0;
        }

        scalar maxOverlap() const
        {
            return contact_.valid() ? contact_->maxOverlap() : 0;
        }

        //- Pairs still overlapping by the allowance they started with
        label toleratedContacts() const
        {
            return contact_.valid() ? contact_->tolerated() : 0;
        }

        //- Pairs overlapping by more than 10 % of the contact thickness
        //  beyond their allowance
        label deepContacts() const
        {
            return contact_.valid() ? contact_->deep() : 0;
        }

        scalar contactForce() const
        {
            return contact_.valid() ? contact_->normalForce() : 0;
        }

        scalar lubricationForce() const
        {
            return contact_.valid() ? contact_->lubricationForce() : 0;
        }

        //- Seconds spent moving bundles so far
        scalar cpuTime() const
        {
            return cpuTime_;
        }

        //- CPU seconds so far sampling, restoring lengths, in contact, in
        //  drag and reaction
        const FixedList<scalar, 4>& split() const
        {
            return split_;
        }

        //- CPU seconds so far in contact finding pairs, in lubrication, in
        //  the sweeps (with the lengths and molds between them)
        //  and in the statistics and allowances
        const FixedList<scalar, 4>& contactSplit() const
        {
            return contactSplit_;
        }

        //- Sweeps of the last step
        label sweeps() const
        {
            return sweeps_;
        }

        //- The last step's last sweep: its largest correction relative to
        //  the contact thickness (below contactTolerance: converged)
        scalar sweepResidual() const
        {
            return sweepResidual_;
        }

        //- Candidate pairs of the last step
        label contactPairs() const
        {
            return contact_.valid() ? contact_->pairs() : 0;
        }

        //- Fraction of the point neighbourhoods taken from the lists
        scalar reuseFraction() const
        {
            return reuses_/max(searches_ + reuses_, scalar(1));
        }

        //- Write <time>/bundles.csv and VTK/bundles_<timeIndex>.vtk (master)
        //  and, two-way, the last step's reaction (every rank)
        void write() const;
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
