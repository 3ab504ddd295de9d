"""Mesh -> Part: shells that share their edges, and solids.

The kernel's :class:`~FacetonWorkbench.bounding.Mesh` is a conforming polygon mesh: vertices
shared between faces, every face planar and convex, closed shells wound outwards. Building it
face by face through Part's Python API (``Part.Edge`` / ``Part.Wire`` / ``Part.Face`` /
``Part.Shell``) costs about 0.3-0.6 ms a face, mostly in ``Part.Shell``'s shape fixing. This
module instead writes the B-rep directly in OpenCASCADE's native BREP text format and has OCC
parse it in one call (``Part.Shape.importBrepFromString``): one ``Geom_Plane`` per face, one
``Geom_Line`` and one ``TopoDS_Edge`` per mesh edge, shared by the faces on both sides, one
``TopoDS_Vertex`` per mesh vertex. The topology is exactly the mesh's, so a closed mesh gives a
closed, valid shell, and a 50-face shell is built in well under a millisecond
(``bench/bench_recompute.py`` measures it against the API path, kept here as
``method="api"`` for reference and for tests that compare the two).

Face order is part of the contract: the faces of the returned shape are the mesh's faces
shell by shell (``mesh.shells`` order), each shell's faces in mesh order. ``BuiltShape.owners``
gives, per face of the shape (``shape.Faces[i]``, i.e. ``Face{i+1}``), the faceton that owns it.

Tolerances: the kernel's vertices lie on their planes up to rounding relative to the scene's
size. Each vertex gets the tolerance that covers its distance to every plane of the faces
around it (at least OCC's ``Precision::Confusion``, 1e-7 mm), each edge the larger of its
vertices' and each face the default; OCC's rule "face <= edge <= vertex" holds, and
``isValid()`` passes without any shape healing.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

import FreeCAD
import Part

CONFUSION = 1e-7  # OCC's Precision::Confusion() in mm


class OpenShellError(ValueError):
    """A shell that is not closed was asked to become a solid. Names the facetons at fault."""

    def __init__(self, facetons: Sequence[str], open_edges: int):
        self.facetons = tuple(facetons)
        self.open_edges = int(open_edges)
        names = ", ".join(self.facetons) if self.facetons else "(none)"
        super().__init__(
            f"the model is not closed: {self.open_edges} open edge(s) on faceton(s) {names}; "
            f"move or add facetons so that these faces are bounded on every side")


@dataclass
class BuiltShape:
    """A Part shape built from a mesh and, per face of the shape, the faceton that owns it."""

    shape: "Part.Shape"
    owners: List[str]        # per shape.Faces[i]
    mesh_faces: List[int]    # per shape.Faces[i]: the index of the mesh face it came from


def _face_planes(vertices: List[List[float]], faces: Sequence[Tuple[int, ...]]):
    """Per face: unit normal (Newell's method, following the winding) and centroid.

    Plain Python arithmetic on lists: for polygons of a handful of vertices this is several
    times faster than numpy's per-call overhead.
    """
    normals, centroids = [], []
    for fi, f in enumerate(faces):
        nx = ny = nz = cx = cy = cz = 0.0
        m = len(f)
        for k in range(m):
            x0, y0, z0 = vertices[f[k]]
            x1, y1, z1 = vertices[f[(k + 1) % m]]
            nx += (y0 - y1) * (z0 + z1)
            ny += (z0 - z1) * (x0 + x1)
            nz += (x0 - x1) * (y0 + y1)
            cx += x0
            cy += y0
            cz += z0
        length = math.sqrt(nx * nx + ny * ny + nz * nz)
        if not length > 0.0:
            raise ValueError(f"mesh face {fi} is degenerate (zero area)")
        normals.append((nx / length, ny / length, nz / length))
        centroids.append((cx / m, cy / m, cz / m))
    return normals, centroids


def _plane_axes(n):
    """Deterministic in-plane unit axes (x, y) for the unit normal ``n``, with x × y = n."""
    ax, ay, az = abs(n[0]), abs(n[1]), abs(n[2])
    if ax <= ay and ax <= az:
        x = (0.0, -n[2], n[1])      # e_x × n
    elif ay <= az:
        x = (n[2], 0.0, -n[0])      # e_y × n
    else:
        x = (-n[1], n[0], 0.0)      # e_z × n
    length = math.sqrt(x[0] ** 2 + x[1] ** 2 + x[2] ** 2)
    x = (x[0] / length, x[1] / length, x[2] / length)
    y = (n[1] * x[2] - n[2] * x[1], n[2] * x[0] - n[0] * x[2], n[0] * x[1] - n[1] * x[0])
    return x, y


def _shell_order(mesh) -> List[List[int]]:
    return [list(s.faces) for s in mesh.shells]


def _vertex_tolerances(vertices, faces, normals, centroids) -> List[float]:
    """Per vertex: twice its largest distance to the plane of a face around it (>= 1e-7)."""
    tol = [CONFUSION] * len(vertices)
    for fi, f in enumerate(faces):
        nx, ny, nz = normals[fi]
        cx, cy, cz = centroids[fi]
        for v in f:
            x, y, z = vertices[v]
            d = 2.0 * abs((x - cx) * nx + (y - cy) * ny + (z - cz) * nz)
            if d > tol[v]:
                tol[v] = d
    return tol


def mesh_to_brep(mesh, shells: Optional[List[List[int]]] = None) -> Tuple[str, List[int]]:
    """The BREP text of ``mesh`` (one shell, or a compound of shells) and the face order.

    ``shells`` selects and orders the faces (lists of mesh face indices, one per shell);
    default: ``mesh.shells``.
    """
    vertices = np.asarray(mesh.vertices, dtype=float).tolist()
    faces = mesh.faces
    if shells is None:
        shells = _shell_order(mesh)
    wanted = [fi for members in shells for fi in members]
    normals, centroids = _face_planes(vertices, faces)
    vtol = _vertex_tolerances(vertices, faces, normals, centroids)
    r = repr

    # TShapes are written in dependency order; a reference to the k-th written of K is K-k+1,
    # so references are written as placeholders and numbered once K is known.
    entries: List[str] = []
    vert_pos: Dict[int, int] = {}
    for v in sorted({v for fi in wanted for v in faces[fi]}):
        x, y, z = vertices[v]
        entries.append(f"Ve\n{r(vtol[v])}\n{r(x)} {r(y)} {r(z)}\n0 0\n\n0101101\n*")
        vert_pos[v] = len(entries)

    curves: List[str] = []
    edge_pos: Dict[Tuple[int, int], int] = {}
    surfaces: List[str] = []
    face_pos: Dict[int, int] = {}
    for fi in wanted:
        f = faces[fi]
        m = len(f)
        refs = []
        for k in range(m):
            a, b = f[k], f[(k + 1) % m]
            key = (a, b) if a < b else (b, a)
            pos = edge_pos.get(key)
            if pos is None:
                (xa, ya, za), (xb, yb, zb) = vertices[key[0]], vertices[key[1]]
                dx, dy, dz = xb - xa, yb - ya, zb - za
                length = math.sqrt(dx * dx + dy * dy + dz * dz)
                if not length > 0.0:
                    raise ValueError(f"mesh edge {key} has zero length")
                curves.append(f"1 {r(xa)} {r(ya)} {r(za)} "
                              f"{r(dx / length)} {r(dy / length)} {r(dz / length)} \n")
                etol = r(max(vtol[key[0]], vtol[key[1]]))
                entries.append(f"Ed\n {etol} 1 1 0\n1  {len(curves)} 0 0 {r(length)}\n0\n\n"
                               f"0101000\n+{{{vert_pos[key[0]]}}} 0 -{{{vert_pos[key[1]]}}} 0 *")
                pos = edge_pos[key] = len(entries)
            refs.append(f"{'+' if a < b else '-'}{{{pos}}} 0")
        n = normals[fi]
        x, y = _plane_axes(n)
        surfaces.append("1 " + " ".join(r(t) for t in (*centroids[fi], *n, *x, *y)) + " \n")
        entries.append(f"Wi\n\n0101100\n{' '.join(refs)} *")
        entries.append(f"Fa\n0  {CONFUSION} {len(surfaces)} 0\n\n0101000\n+{{{len(entries)}}} 0 *")
        face_pos[fi] = len(entries)

    shell_pos: List[int] = []
    for members in shells:
        refs = " ".join(f"+{{{face_pos[fi]}}} 0" for fi in members)
        entries.append(f"Sh\n\n0101000\n{refs} *")
        shell_pos.append(len(entries))
    if len(shell_pos) != 1:
        refs = " ".join(f"+{{{p}}} 0" for p in shell_pos)
        entries.append(f"Co\n\n1100000\n{refs} *")
    total = len(entries)
    numbers = [str(total - p + 1) for p in range(total + 1)]
    body = "\n".join(e.format(*numbers) if "{" in e else e for e in entries)
    text = ("\nCASCADE Topology V1, (c) Matra-Datavision\nLocations 0\nCurve2ds 0\n"
            f"Curves {len(curves)}\n{''.join(curves)}"
            "Polygon3D 0\nPolygonOnTriangulations 0\n"
            f"Surfaces {len(surfaces)}\n{''.join(surfaces)}"
            f"Triangulations 0\n\nTShapes {total}\n{body}\n\n+1 0 \n")
    return text, wanted


def mesh_to_shape(mesh, method: str = "brep") -> BuiltShape:
    """Part shape of the mesh: one ``Part.Shell`` per connected shell, compounded if several.

    ``method="brep"`` (default) writes and parses native BREP text; ``method="api"`` builds the
    same topology through ``Part.Edge``/``Part.Wire``/``Part.Face``/``Part.Shell`` (slower; kept
    as the reference). An empty mesh gives an empty compound.
    """
    if not mesh.faces:
        return BuiltShape(Part.Compound([]), [], [])
    if method == "brep":
        text, order = mesh_to_brep(mesh)
        shape = Part.Shape()
        shape.importBrepFromString(text, False)
        if len(order) == len(shape.Faces) and shape.ShapeType == "Compound" \
                and len(shape.SubShapes) == 1:
            shape = shape.SubShapes[0]
    elif method == "api":
        shape, order = _mesh_to_shape_api(mesh)
    else:
        raise ValueError(f"unknown method {method!r} (use 'brep' or 'api')")
    if len(shape.Faces) != len(order):
        raise RuntimeError(f"B-rep has {len(shape.Faces)} faces, mesh {len(order)}")
    return BuiltShape(shape, [mesh.owners[fi] for fi in order], order)


def _mesh_to_shape_api(mesh):
    V = FreeCAD.Vector
    vertices = np.asarray(mesh.vertices, dtype=float).tolist()
    normals, centroids = _face_planes(vertices, mesh.faces)
    pv = {}
    edges = {}
    shells, order = [], []
    for members in _shell_order(mesh):
        part_faces = []
        for fi in members:
            f = mesh.faces[fi]
            es = []
            for k in range(len(f)):
                a, b = f[k], f[(k + 1) % len(f)]
                key = (a, b) if a < b else (b, a)
                e = edges.get(key)
                if e is None:
                    for v in key:
                        if v not in pv:
                            pv[v] = Part.Vertex(V(*vertices[v]))
                    e = edges[key] = Part.Edge(pv[key[0]], pv[key[1]])
                es.append(e)
            plane = Part.Plane(V(*centroids[fi]), V(*normals[fi]))
            part_faces.append(Part.Face(plane, Part.Wire(es)))
            order.append(fi)
        shells.append(Part.Shell(part_faces))
    shape = shells[0] if len(shells) == 1 else Part.Compound(shells)
    return shape, order


def mesh_to_solids(mesh) -> List["Part.Solid"]:
    """One solid per closed shell of the mesh, each with positive volume.

    Raises :class:`OpenShellError` (before building anything) when any shell is open, naming the
    facetons whose faces carry open edges, so that a caller never gets a partial result.
    """
    shells = mesh.shells
    if not shells:
        raise OpenShellError([], 0)
    if not all(s.closed for s in shells):
        raise OpenShellError(mesh.open_facetons, len(mesh.open_edges))
    solids = []
    for s in shells:
        text, _ = mesh_to_brep(mesh, [list(s.faces)])
        sh = Part.Shape()
        sh.importBrepFromString(text, False)
        shell = sh if sh.ShapeType == "Shell" else sh.Shells[0]
        solid = Part.Solid(shell)
        if solid.Volume < 0:
            solid.reverse()
        solids.append(solid)
    return solids
