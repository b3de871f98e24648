"""An Abaqus input deck of the molded part's fiber orientation, for an analyst to open and run.

The deck holds the mesh (``*NODE``; ``*ELEMENT, TYPE=C3D8R``: reduced-integration hexahedra,
the solid element for thin composite parts in bending with hourglass control; not meshio's
hybrid C3D8RH, which is for incompressible materials), element sets ``SMC`` and ``AIR`` (cells
with less than half SMC), and per element of ``SMC``:

- the local material axes from the orientation tensor's principal directions, as a
  ``*DISTRIBUTION`` of ``COORD3D`` pairs (a point on local axis 1 = the main fiber direction,
  a point in the 1-2 plane = the second direction) and ``*ORIENTATION, DEFINITION=COORDINATES``
  referring to it; ``*SOLID SECTION, ORIENTATION=FIBERS`` applies it to ``SMC``;
- the orientation tensor's principal values (a1 >= a2 >= a3, in the local axes) and the fiber
  volume fraction as a ``*DISTRIBUTION`` of ``RATIO`` values (``FIBER_STATE``), for a
  user material or a mapping to homogenised stiffness.

The material ``SMC`` is a placeholder the analyst replaces (isotropic, E = 1 Pa, marked in the
deck). Units: metres (the smcFoam mesh at the exported time) or the unit of the part mesh the
orientation was mapped onto, everything else dimensionless.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def principal_axes(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues (n, 3) in decreasing order and eigenvectors (n, 3, 3) as columns, a
    right-handed set (e1 x e2 = e3), of symmetric tensors A (n, 3, 3)."""
    w, V = np.linalg.eigh(A)
    w, V = w[:, ::-1], V[:, :, ::-1]
    flip = np.einsum("ni,ni->n", np.cross(V[:, :, 0], V[:, :, 1]), V[:, :, 2]) < 0
    V[flip, :, 2] *= -1
    return w, V


def _lines(rows, fmt: str) -> str:
    return "".join(fmt.format(*r) for r in rows)


def _element_distribution(name: str, kinds: str, default: str, labels: np.ndarray,
                          values: np.ndarray) -> str:
    """A ``*DISTRIBUTION`` of per-element values (a row of ``values`` per label) with its
    ``*DISTRIBUTION TABLE`` of ``kinds`` and the default line Abaqus requires first."""
    return (f"*DISTRIBUTION TABLE, NAME={name}_TABLE\n{kinds}\n"
            f"*DISTRIBUTION, NAME={name}, LOCATION=ELEMENT, TABLE={name}_TABLE\n"
            f", {default}\n"
            + _lines(np.column_stack([labels, values]),
                     "{:.0f}, " + ", ".join(["{:.9g}"] * values.shape[1]) + "\n"))


def write_deck(path: str | Path, points: np.ndarray, hexes: np.ndarray, A: np.ndarray,
               fiber_fraction: np.ndarray, smc: np.ndarray, title: str,
               length_unit: str = "m") -> Path:
    """Write the deck (see the module docstring). ``points`` (p, 3) in ``length_unit``, ``hexes``
    (n, 8) node indices from 0 in VTK order (Abaqus's C3D8 order), ``A`` (n, 3, 3),
    ``fiber_fraction`` and ``smc`` (the SMC fraction) per element."""
    path = Path(path)
    w, V = principal_axes(A)
    labels = np.arange(1, len(hexes) + 1)
    in_smc = smc >= 0.5
    out = [f"*HEADING\n{title}\n** units: {length_unit} (coordinates); orientation and fiber fraction "
           "dimensionless. Written by foamsmc export.\n",
           "*NODE\n", _lines(zip(range(1, len(points) + 1), *points.T),
                             "{:d}, {:.12g}, {:.12g}, {:.12g}\n"),
           "*ELEMENT, TYPE=C3D8R, ELSET=ALL\n",
           _lines(np.column_stack([labels, hexes + 1]), "{:d}, " + ", ".join(["{:d}"] * 8) + "\n")]
    sets = [(name, m) for name, m in (("SMC", labels[in_smc]), ("AIR", labels[~in_smc]))
            if m.size]                                    # Abaqus refuses empty sets
    for name, members in sets:
        out.append(f"*ELSET, ELSET={name}\n")
        out.append("".join(", ".join(map(str, members[i:i + 16])) + "\n"
                           for i in range(0, len(members), 16)))
    a, b = V[:, :, 0], V[:, :, 1]                 # a point on axis 1, one in the 1-2 plane
    out += ["** local axes: 1 = the main fiber direction (A's largest principal value), "
            "2 = the second\n",
            _element_distribution("FIBER_AXES", "COORD3D, COORD3D", "1., 0., 0., 0., 1., 0.",
                                  labels[in_smc], np.column_stack([a, b])[in_smc]),
            "*ORIENTATION, NAME=FIBERS, DEFINITION=COORDINATES\nFIBER_AXES\n",
            "** principal values a1 >= a2 >= a3 of A (in the local axes) and the fiber volume "
            "fraction\n",
            _element_distribution("FIBER_STATE", "RATIO, RATIO, RATIO, RATIO",
                                  "0.333333333, 0.333333333, 0.333333333, 0.",
                                  labels[in_smc], np.column_stack([w, fiber_fraction])[in_smc]),
            "** placeholders: replace with the analyst's homogenised SMC (e.g. from FIBER_STATE)\n"]
    for name, _ in sets:
        fibers = ", ORIENTATION=FIBERS" if name == "SMC" else ""
        out.append(f"*SOLID SECTION, ELSET={name}, MATERIAL={name}{fibers}\n,\n")
        out.append(f"*MATERIAL, NAME={name}\n*ELASTIC\n"
                   + ("1., 0.3\n" if name == "SMC" else "1e-6, 0.\n"))
    path.write_text("".join(out))
    return path


def read_deck(path: str | Path) -> dict:
    """The keyword blocks of a deck written by :func:`write_deck`: ``{keyword line: [data
    lines]}`` in order (comments dropped), for checks and for tools reading it back."""
    blocks: dict[str, list[list[str]]] = {}
    key = None
    for line in Path(path).read_text().splitlines():
        if line.startswith("**") or not line.strip():
            continue
        if line.startswith("*"):
            key = line.strip()
            blocks.setdefault(key, [])
            continue
        blocks[key].append([v.strip() for v in line.split(",")])
    return blocks
