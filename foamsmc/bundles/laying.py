"""Laying a drawn bundle population without interpenetration (model.md §5, docs/bundles.md).

The generator draws each bundle's height independently, so crossing bundles interpenetrate.
Here the nodes move in z only: the plan view is kept, hence the planar orientation, the fiber
volume fraction (to the length the slopes add, ~1e-4) and the short bundles at the edges. Every
pair of segments of different bundles whose axes pass within the contact diameter t in plan is
a constraint |z_a(s) - z_b(t)| >= sqrt(t^2 - d_xy^2) at their closest points in plan; the
constraints are projected Jacobi-wise (each node moved by the mean of its violated pairs'
corrections, weighted by the barycentric weights, then clamped to [t/2, h - t/2]), with the
diameter grown from a fifth of t to t over the first half of the sweeps so that pairs can
still pass each other while the stack is loose. Which one lies on top is decided by the drawn
heights, i.e. by the sheets: a sheet's bundles rest mostly on the sheet below.

With the card's area-equivalent diameter (0.195 mm) this jams (docs/bundles.md); with the flat
tape's thickness (the card's ``bundle_thickness``) it converges.
"""

from __future__ import annotations

import dataclasses

import numpy as np


#: sweeps between two searches of the pairs close in z, and how close (thicknesses)
REFRESH, MARGIN = 20, 4.0


@dataclasses.dataclass(frozen=True)
class Laying:
    """What the laying left: pairs within t in plan, the overlapping ones, the deepest overlap
    (a fraction of t), the sweeps taken, and A_zz of the laid population."""
    pairs: int
    overlapping: int
    deepest: float
    sweeps: int
    A_zz: float

    def __str__(self) -> str:
        return (f"{self.pairs} crossing pairs, {self.overlapping} overlapping after "
                f"{self.sweeps} sweeps (the deepest {self.deepest:.2%} of the thickness), "
                f"A_zz {self.A_zz:.2g}")


def closest_points(p0, p1, q0, q1):
    """Parameters s, t in [0, 1] of the closest points of the segments p0-p1 and q0-q1 (arrays
    (n, 2) or (n, 3)) and their distance (Ericson, Real-Time Collision Detection, 2005, 5.1.9)."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a, e, f = (d1 * d1).sum(1), (d2 * d2).sum(1), (d2 * r).sum(1)
    c, b = (d1 * r).sum(1), (d1 * d2).sum(1)
    den = a * e - b * b
    s = np.where(den > 1e-12 * a * e, np.clip((b * f - c * e) / np.where(den > 0, den, 1), 0, 1), 0)
    t = (b * s + f) / e
    s = np.where(t < 0, np.clip(-c / a, 0, 1), np.where(t > 1, np.clip((b - c) / a, 0, 1), s))
    t = np.clip(t, 0, 1)
    gap = p0 + d1 * s[:, None] - q0 - d2 * t[:, None]
    return s, t, np.sqrt((gap * gap).sum(1))


def crossing_pairs(bundles, thickness: float):
    """Segments (i, j) of different bundles whose axes pass within ``thickness`` in plan: the
    pairs that may ever touch while the nodes move in z only."""
    from scipy.spatial import cKDTree

    seg = bundles.segment_nodes()
    P0, P1 = bundles.nodes[seg[:, 0]], bundles.nodes[seg[:, 1]]
    which = bundles.segment_bundle()
    reach = np.linalg.norm(P1 - P0, axis=1).max() + thickness
    pairs = cKDTree(0.5 * (P0 + P1)[:, :2]).query_pairs(reach, output_type="ndarray")
    pairs = pairs[which[pairs[:, 0]] != which[pairs[:, 1]]]
    i, j = pairs.T
    _, _, dxy = closest_points(P0[i, :2], P1[i, :2], P0[j, :2], P1[j, :2])
    near = dxy < thickness
    return i[near], j[near]


def lay(bundles, height: float, thickness: float, sweeps: int = 3000,
        tolerance: float = 0.01, grow_from: float = 0.2, bending: float = 0.0):
    """``bundles`` with their nodes' heights relaxed so that no two segments are closer than
    ``thickness`` (to ``tolerance`` of it), within [t/2, height - t/2]; and a :class:`Laying`.
    Stops early once no pair overlaps by more than the tolerance at the full thickness.
    ``bending`` > 0 smooths z along each bundle after every sweep (z_k += bending/2 times its
    second difference): a bundle's bending stiffness, crudely."""
    seg = bundles.segment_nodes()
    i, j = crossing_pairs(bundles, thickness)
    idx = np.stack([seg[i, 0], seg[i, 1], seg[j, 0], seg[j, 1]])
    z = bundles.nodes[:, 2].copy()
    x = bundles.nodes.copy()

    def closest(z):
        """Per pair: the weights of its closest points' heights (their z difference is w.z),
        and the least z difference that keeps them ``thickness`` apart."""
        x[:, 2] = z
        s, t, _ = closest_points(x[idx[0]], x[idx[1]], x[idx[2]], x[idx[3]])
        w = np.stack([1 - s, s, -(1 - t), -t])
        plan = np.einsum("kp,kpd->pd", w, x[idx][:, :, :2])
        return w, np.sqrt(np.maximum(thickness ** 2 - (plan * plan).sum(1), 0))

    lo, hi = thickness / 2, height - thickness / 2
    inner = np.ones(len(z), bool)
    inner[bundles.start[:-1]] = inner[bundles.start[1:] - 1] = False
    mid = np.flatnonzero(inner)
    np.clip(z, lo, hi, out=z)
    grow = max(sweeps // 2, 1)
    # the closest points move with the heights: taken again every REFRESH sweeps, with the
    # pairs close enough in z to touch before the next refresh (and before stopping)
    done, refreshed = 0, -REFRESH
    while done < sweeps:
        f = min(1.0, grow_from + (1 - grow_from) * done / grow)
        if done - refreshed >= REFRESH:
            w_all, full_all = closest(z)
            dz_all = np.einsum("kp,kp->p", w_all, z[idx])
            if f == 1.0 and not np.any(np.abs(dz_all) < full_all - tolerance * thickness):
                break
            a = np.flatnonzero(np.abs(dz_all) < full_all + MARGIN * thickness)
            w, full, ia = w_all[:, a], full_all[a], idx[:, a]
            ww = (w * w).sum(0)
            refreshed = done
        done += 1
        need = np.sqrt(np.maximum(full ** 2 - (1 - (1.02 * f) ** 2) * thickness ** 2, 0))
        dz = np.einsum("kp,kp->p", w, z[ia])
        short = np.abs(dz) < need
        delta = np.where(short, np.where(dz >= 0, 1.0, -1.0) * need - dz, 0.0)
        move = np.bincount(ia.ravel(), (w * delta / ww).ravel(), len(z))
        count = np.bincount(ia.ravel(), np.tile(short, 4).astype(float), len(z))
        z += move / np.maximum(count, 1)
        if bending > 0:
            z[mid] += 0.5 * bending * (z[mid - 1] - 2 * z[mid] + z[mid + 1])
        np.clip(z, lo, hi, out=z)
    w_all, full_all = closest(z)                   # also puts the final heights into x
    depth = full_all - np.abs(np.einsum("kp,kp->p", w_all, z[idx]))
    laid = dataclasses.replace(bundles, nodes=x)
    return laid, Laying(len(i), int(np.sum(depth > 0)), float(depth.max(initial=0) / thickness),
                        done, float(laid.orientation_tensor()[2, 2]))
