"""The initial bundle population of a stack (model.md §5; paper section 3.2).

Bundles are straight chains of ``n`` segments of length ``l_seg`` (the card's bundle length
``l = n l_seg``), lying in the plane of the stack at a height uniform in [R, h0 - R] (R the
bundle's equivalent radius) with planar-isotropic directions.  Their centres are drawn
uniformly over the stack extended by l/2 in x and y, and the segments whose midpoints fall
outside the stack are removed: a straight chain cut by a box stays one piece, shorter at the
edges, and the line density inside the stack is uniform.  Bundles are drawn until the kept
segments reach the fiber volume f V_stack (at most one bundle more).  The bundles are then
ordered along a Z-order curve of their centres (cells one segment across), so that bundles
that touch lie close in memory: the solver's contact sweeps and samplings run through them in
that order.  SI units throughout.
"""

from __future__ import annotations

import dataclasses

import numpy as np


@dataclasses.dataclass(frozen=True)
class Bundles:
    """A bundle population: ``nodes`` (N, 3) in m, bundle b's nodes are
    ``nodes[start[b]:start[b + 1]]``; ``sheet`` (B,) the sheet it starts in (1 = bottom),
    ``tagged`` (B,) bool; ``area`` the cross-section (m^2)."""

    nodes: np.ndarray
    start: np.ndarray
    sheet: np.ndarray
    tagged: np.ndarray
    area: float

    @property
    def count(self) -> int:
        return len(self.start) - 1

    def segment_nodes(self) -> np.ndarray:
        """Node indices (S, 2) of every segment, bundle by bundle (no segment joins two
        bundles)."""
        first = np.arange(len(self.nodes) - 1)
        inner = np.ones(len(first), dtype=bool)
        inner[self.start[1:-1] - 1] = False
        return np.column_stack([first[inner], first[inner] + 1])

    def segment_ends(self) -> np.ndarray:
        """End points (S, 2, 3) of every segment, m."""
        return self.nodes[self.segment_nodes()]

    def segments(self) -> np.ndarray:
        """Segment vectors (S, 3), bundle by bundle."""
        ends = self.segment_ends()
        return ends[:, 1] - ends[:, 0]

    def midpoints(self) -> np.ndarray:
        """Segment midpoints (S, 3), m."""
        return self.segment_ends().mean(axis=1)

    def segment_bundle(self) -> np.ndarray:
        """The bundle index of every segment of :meth:`segments`."""
        return np.repeat(np.arange(self.count), np.diff(self.start) - 1)

    def lengths(self) -> np.ndarray:
        """Bundle lengths (B,), m."""
        seg = np.linalg.norm(self.segments(), axis=1)
        return np.bincount(self.segment_bundle(), seg, minlength=self.count)

    def fiber_volume(self) -> float:
        """Total bundle volume, m^3."""
        return float(self.area * np.linalg.norm(self.segments(), axis=1).sum())

    def orientation_tensor(self) -> np.ndarray:
        """Length-weighted orientation tensor A = sum l_s p p / sum l_s of all segments."""
        d = self.segments()
        lengths = np.linalg.norm(d, axis=1)
        p = d / lengths[:, None]
        return np.einsum("s,si,sj->ij", lengths, p, p) / lengths.sum()


def generate(stack_length: float, width: float, height: float, *, bundle_length: float,
             segment_length: float, area: float, volume_fraction: float, sheets: int = 1,
             tagged=(), seed: int = 0, batch: int = 4096) -> Bundles:
    """The bundles of a stack x in [0, stack_length], y in [-width/2, width/2],
    z in [0, height] (module docstring).  ``tagged``: sheet numbers (1 = bottom)."""
    n = int(round(bundle_length / segment_length))
    radius = np.sqrt(area / np.pi)
    if height <= 2 * radius:
        raise ValueError(f"the stack ({height * 1e3:g} mm) is thinner than a bundle "
                         f"({2e3 * radius:g} mm)")
    target = volume_fraction * stack_length * width * height
    rng = np.random.default_rng(seed)
    half = 0.5 * bundle_length
    offsets = (np.arange(n + 1) - 0.5 * n) * segment_length      # nodes along the axis
    pieces, sheet_of, volume = [], [], 0.0
    while volume < target:
        c = np.column_stack([rng.uniform(-half, stack_length + half, batch),
                             rng.uniform(-0.5 * width - half, 0.5 * width + half, batch),
                             rng.uniform(radius, height - radius, batch)])
        phi = rng.uniform(0.0, np.pi, batch)
        p = np.column_stack([np.cos(phi), np.sin(phi), np.zeros(batch)])
        nodes = c[:, None, :] + offsets[None, :, None] * p[:, None, :]       # (batch, n+1, 3)
        mid = 0.5 * (nodes[:, 1:] + nodes[:, :-1])
        inside = ((mid[..., 0] >= 0) & (mid[..., 0] <= stack_length)
                  & (np.abs(mid[..., 1]) <= 0.5 * width))
        for b in np.flatnonzero(inside.any(axis=1)):
            k = np.flatnonzero(inside[b])                 # contiguous: a line cut by a box
            pieces.append(nodes[b, k[0]:k[-1] + 2])
            sheet_of.append(min(int(c[b, 2] / height * sheets) + 1, sheets))
            volume += area * segment_length * len(k)
            if volume >= target:
                break
    order = z_order(np.array([q.mean(axis=0)[:2] for q in pieces]), segment_length)
    pieces = [pieces[i] for i in order]
    start = np.concatenate([[0], np.cumsum([len(q) for q in pieces])])
    sheet = np.array(sheet_of, dtype=int)[order]
    return Bundles(np.concatenate(pieces), start, sheet, np.isin(sheet, list(tagged)), area)


def z_order(points: np.ndarray, cell: float) -> np.ndarray:
    """The order of the 2D ``points`` (P, 2) along a Z-order (Morton) curve over cells
    ``cell`` across: the bits of the cell indices interleaved, y above x (stable)."""
    index = np.floor((points - points.min(axis=0)) / cell).astype(np.uint64)
    key = np.zeros(len(points), dtype=np.uint64)
    for bit in range(21):
        for axis in (0, 1):
            key |= ((index[:, axis] >> np.uint64(bit)) & np.uint64(1)) << np.uint64(2 * bit + axis)
    return np.argsort(key, kind="stable")


def from_case(case) -> Bundles:
    """The bundles of a case with a ``bundles`` section: the stack of the smcFoam strip
    (numerics.foam.strip_width wide), the card's bundle length, cross-section and fiber
    volume fraction."""
    from foamsmc.errors import InputError

    b, f = case.bundles, case.material.fibers
    g = case.geometry
    try:
        return generate(g.stack_length, case.numerics.foam.strip_width, g.stack_height,
                        bundle_length=f.length, segment_length=b.segment_length,
                        area=f.bundle_area, volume_fraction=f.volume_fraction,
                        sheets=b.sheets, tagged=b.tagged, seed=b.seed)
    except ValueError as exc:
        raise InputError(str(exc), file=case.file, key="bundles") from None


def write_vtu(bundles: Bundles, path) -> None:
    """The bundles as VTK polylines (one line cell per segment) for ParaView / pyvista, with
    cell data bundle, sheet and tagged."""
    import meshio

    which = bundles.segment_bundle()
    meshio.write(path, meshio.Mesh(bundles.nodes, [("line", bundles.segment_nodes())], cell_data={
        "bundle": [which], "sheet": [bundles.sheet[which]],
        "tagged": [bundles.tagged[which].astype(np.int8)]}), file_format="vtu")


def write_csv(bundles: Bundles, path) -> None:
    """One row per node: bundle, node, x, y, z (m), sheet, tagged."""
    counts = np.diff(bundles.start)
    bundle = np.repeat(np.arange(bundles.count), counts)
    node = np.arange(len(bundles.nodes)) - np.repeat(bundles.start[:-1], counts)
    rows = np.column_stack([bundle, node, bundles.nodes, bundles.sheet[bundle],
                            bundles.tagged[bundle]])
    np.savetxt(path, rows, delimiter=",", header="bundle,node,x,y,z,sheet,tagged",
               comments="", fmt=["%d", "%d", "%.10g", "%.10g", "%.10g", "%d", "%d"])
