"""meshdenoise: feature-preserving denoising of triangle meshes (ASO and the methods it is
compared with), on numpy arrays.

    import meshdenoise as md
    mesh = md.read("noisy.ply")                  # Mesh: V float64 (n, 3), F int32 (m, 3), attributes
    r = md.denoise(mesh.V, mesh.F)               # preset "auto": parameters from the mesh
    md.write("clean.ply", mesh.with_vertices(r.V))   # colours, polygons, ... as read

Every method's parameters are keyword arguments named as the CLI's options ('-' as '_'), with
the library's defaults, ranges and messages; md.methods() lists them. docs/python.md has more.
"""
from __future__ import annotations

import copy as _copy
import dataclasses as _dataclasses
import functools as _functools
import os as _os
import warnings as _warnings
from typing import Any, Callable, Dict, List, Optional

import numpy as _np

from . import _docs
from . import _meshdenoise as _core
from ._meshdenoise import (Attributes, Error, InvalidMeshError, InvalidParameterError, IoError,
                           MismatchError)

__version__ = _core.__version__

__all__ = [
    "Error", "IoError", "InvalidMeshError", "InvalidParameterError", "MismatchError",
    "DroppedAttributesWarning", "Attributes", "Mesh", "Result", "NormalsResult", "VerticesResult",
    "UnfoldResult", "denoise", "filter_normals", "update_vertices", "unfold", "add_noise",
    "msae", "ev2", "face_normal_angles", "evaluate", "info",
    "read", "write", "methods", "presets", "shape", "batch", "from_open3d", "to_open3d",
]

# Extensions the library reads and writes itself; others go through meshio when it imports.
NATIVE_EXTENSIONS = (".obj", ".off", ".ply", ".stl")


class DroppedAttributesWarning(UserWarning):
    """md.write wrote to a format that cannot hold some of the mesh's attributes (the CLI's
    "warning: OUT: dropped: ..."); the message names them."""


@_dataclasses.dataclass
class Mesh:
    """A triangle mesh: V float64 (n, 3), F int32 (m, 3) (polygons fan-triangulated); for a mesh
    read from a file also `path`, the reader's `report` (format, binary, polygons_read,
    non_triangles, welded_vertices, attributes, notes) and `attributes`: everything else the file
    held (an md.Attributes: polygons, colours, normals, texture coordinates, groups, materials,
    comments, unknown PLY data), which md.write writes back. Unpacks as `V, F = mesh`."""

    V: _np.ndarray
    F: _np.ndarray
    path: Optional[str] = None
    report: Optional[Dict[str, Any]] = None
    attributes: Optional[Attributes] = None

    def __iter__(self):
        return iter((self.V, self.F))

    def with_vertices(self, V) -> "Mesh":
        """The same mesh (F, attributes, path, report) with positions V, e.g. a denoised
        result: md.write(out, mesh.with_vertices(r.V)) keeps everything the file had."""
        return _dataclasses.replace(self, V=V)


@_dataclasses.dataclass
class Result:
    """What denoise() returns (see denoise.__doc__)."""

    V: _np.ndarray
    normals: Optional[_np.ndarray]
    iterations: int
    residual: float
    seconds: float
    seconds_normals: float
    seconds_vertices: float
    reoriented_faces: int
    non_orientable_components: int
    #: what the input held (its topology's counts; every method handles them): edges with one
    #: face, with three or more, components, faces of about zero area, vertices no face uses
    boundary_edges: int
    nonmanifold_edges: int
    components: int
    degenerate_faces: int
    unreferenced_vertices: int
    #: vertices whose every edge is over 100x the median edge length (a scanner's spikes), and
    #: the faces that use them: held out, left as they were, the rest denoised without them
    far_vertices: int
    held_out_faces: int
    method: str
    preset: Optional[str]
    parameters: Dict[str, Any]
    alpha_bbox: Optional[float]
    #: the fold repair (parameter unfold) of the input / of the result: {"folded_faces",
    #: "folded_faces_left", "moved_vertices", "rounds"}, None where it did not run
    unfold_input: Optional[Dict[str, int]] = None
    unfold_output: Optional[Dict[str, int]] = None
    #: preset "auto": {"noise_level", "feature_score", "reason"} the parameters came from; on a
    #: mesh of parts far apart in scale (include/meshdenoise/parts.h) those of the first
    #: (largest) part, and
    #: "parts": [{"faces", "vertices", "method", "parameters", "iterations", "seconds", "auto"}]
    auto: Optional[Dict[str, Any]] = None
    #: each stage's wall seconds and counts ("normals/solve", "normals/cg iterations", ...), as
    #: `meshdenoise denoise --json`'s stage_seconds and stage_counts
    stage_seconds: Dict[str, float] = _dataclasses.field(default_factory=dict)
    stage_counts: Dict[str, int] = _dataclasses.field(default_factory=dict)


@_dataclasses.dataclass
class NormalsResult:
    """What filter_normals() returns."""

    normals: _np.ndarray
    iterations: int
    residual: float
    change: float
    seconds: float
    reoriented_faces: int
    non_orientable_components: int
    method: str
    parameters: Dict[str, Any]


@_dataclasses.dataclass
class VerticesResult:
    """What update_vertices() returns."""

    V: _np.ndarray
    iterations: int
    residual: float
    seconds: float
    reoriented_faces: int
    parameters: Dict[str, Any]


@_dataclasses.dataclass
class UnfoldResult:
    """What unfold() returns."""

    V: _np.ndarray
    folded_faces: int
    folded_faces_left: int
    moved_vertices: int
    rounds: int
    seconds: float
    reoriented_faces: int


ProgressCallable = Callable[[str, int, int, float], Any]


@_functools.lru_cache(maxsize=None)
def _every_methods_parameters():
    """The parameter names every method has (the tables do not change while the module lives)."""
    return frozenset.intersection(*(frozenset(p["name"] for p in m["parameters"]) for m in methods()))


def _resolve_auto(V, F, method, preset, params, may_switch, function="denoise"):
    """preset "auto" (every method): the parameters choose_options() gives for the mesh's
    estimates, under the caller's own keywords. With may_switch and no keyword given, auto may
    end with another method than `method` where it wins on the mesh (as the CLI with no method
    option). Returns (method, preset, params, auto record or None)."""
    if preset != "auto":
        return method, preset, params, None
    # Typos and bad values fail now, not after the choice's seconds on a large mesh.
    _core.check_keywords(method, params, function)
    # A keyword every method has (unfold) applies whichever method auto ends with.
    everywhere = _every_methods_parameters()
    given_any = any(v is not None and k.rstrip("_") not in everywhere for k, v in params.items())
    c = _core.choose_options(V, F, method, may_switch and not given_any)
    # The caller's keywords win, under either spelling (lambda_ or lambda).
    given = {k.rstrip("_") for k, v in params.items() if v is not None}
    merged = {k: v for k, v in c["parameters"].items() if k not in given}
    merged.update(params)
    return c["method"], None, merged, {"noise_level": c["noise_level"],
                                       "feature_score": c["feature_score"], "reason": c["reason"]}


def denoise(V, F, method=None, preset="auto", progress=None, **params) -> Result:
    # method None: ASO, which auto may leave for another method (the CLI without --method).
    may_switch = method is None
    if preset == "auto":
        F = _core.viewable_faces(F)  # int64 narrowed once, not for each call below
        parts = _core.scale_parts(V, F)
        if len(parts) > 1:
            return _denoise_parts(V, F, parts, method or "aso", progress, params, may_switch)
    method, core_preset, params, auto = _resolve_auto(V, F, method or "aso", preset, params,
                                                      may_switch)
    d = _core.denoise(V, F, method, core_preset, params, progress)
    if auto is not None:
        d["preset"] = "auto"
    return Result(**d, auto=auto)


def _denoise_parts(V, F, parts, method, progress, params, may_switch):
    """Preset auto on a mesh whose parts are far apart in scale (include/meshdenoise/parts.h):
    each part gets its own choice, as `meshdenoise denoise` does."""
    autos = []
    for part in parts:
        Vp, Fp = _core.part_mesh(V, F, part)
        part["method"], _, part["params"], a = _resolve_auto(Vp, Fp, method, "auto", params,
                                                              may_switch)
        autos.append(a)
    d = _core.denoise_parts(V, F, parts, progress)
    d["preset"] = "auto"
    for item, a in zip(d["parts"], autos):
        item["auto"] = a
    auto = {**autos[0], "parts": d.pop("parts")}
    return Result(**d, auto=auto)


def _vertex_keywords():
    return {p[k] for p in _docs.VERTEX_PARAMETERS for k in ("keyword", "name")}


def filter_normals(V, F, method="aso", preset="auto", progress=None, **params) -> NormalsResult:
    # The fold repair belongs to denoise() (md.unfold does it alone): not taken here, and auto's
    # choice of it not applied, so the parameters say what ran.
    if params.get("unfold") not in (None, "off"):
        raise InvalidParameterError("filter_normals: unfold applies to denoise() only; repair the "
                                    "mesh with md.unfold(V, F) before or after the stages")
    # The vertex stage's keywords would be reported in parameters and not used.
    vertex = sorted(k for k, v in params.items() if v is not None and k in _vertex_keywords())
    if vertex:
        raise InvalidParameterError(f"filter_normals: {', '.join(vertex)} belong to the vertex "
                                    "stage, which filter_normals does not run (denoise() or "
                                    "update_vertices() take them)")
    # Normals only: auto keeps the method (it could switch to one without a normal stage).
    method, core_preset, params, _ = _resolve_auto(V, F, method, preset, params, False,
                                                   "filter_normals")
    params = {**params, "unfold": "off"}
    return NormalsResult(**_core.filter_normals(V, F, method, core_preset, params, progress))


def update_vertices(V, F, normals, progress=None, **params) -> VerticesResult:
    return VerticesResult(**_core.update_vertices(V, F, normals, params, progress))


def unfold(V, F) -> UnfoldResult:
    """Repair the faces of (V, F) folded over their neighbours (a face whose normal points
    against the vertex normals at all three corners, which noise with a tangential component
    makes): their corners move in their tangent planes to their rings' centroids, in rounds,
    until none is left or after 10 rounds; vertices on boundary or non-manifold edges stay. A
    mesh without folds comes back unchanged. denoise(..., unfold="output") is denoise with
    unfold="off" followed by this, bit for bit (docs/methods/unfold.md)."""
    return UnfoldResult(**_core.unfold(V, F))


denoise.__doc__ = _docs.denoise_doc()
filter_normals.__doc__ = _docs.filter_normals_doc()
update_vertices.__doc__ = _docs.update_vertices_doc()


def add_noise(V, F, level=0.2, direction="normal", fraction=1.0, seed=1) -> _np.ndarray:
    """V displaced by seeded Gaussian noise of `level` x mean edge length (`meshdenoise noise`):
    along the vertex normals (direction="normal") or random directions ("random"), on a
    `fraction` of the vertices (< 1: impulsive noise). Equal seeds give bit-identical output."""
    return _core.add_noise(V, F, float(level), direction, float(fraction), seed)


def msae(V, F, V_ref) -> float:
    """Mean squared angle (rad^2) between the face normals of (V, F) and (V_ref, F)."""
    return _core.normal_error(V, F, V_ref)["msae"]


def face_normal_angles(V, F, V_ref) -> _np.ndarray:
    """Per-face angle (radians, in [0, pi]) between the normals of (V, F) and (V_ref, F)."""
    return _core.face_normal_angles(V, F, V_ref)


def ev2(V, F, V_ref, F_ref) -> float:
    """E_v,2 (mesh units): area-weighted RMS distance of V to the reference surface."""
    return _core.vertex_error(V, F, V_ref, F_ref)["ev2"]


def _split_mesh(V, F, name):
    if isinstance(V, Mesh):
        if F is not None:
            raise TypeError(f"pass {name} as a Mesh or as V, F, not both")
        return V.V, V.F, V
    if F is None:
        raise TypeError(f"{name}: F is missing (pass V and F, or a Mesh)")
    return V, F, None


def evaluate(V, F=None, V_ref=None, F_ref=None) -> Dict[str, Any]:
    """The error metrics of `meshdenoise eval --json`: msae, mean_angle_deg, flipped, ev2,
    ev2_bbox, bbox_diagonal, vertices, faces. Either evaluate(V, F, V_ref, F_ref) or
    evaluate(result_mesh, reference_mesh) with Mesh objects; with meshes read from files the
    dict also has eval --json's "result" and "reference" (their paths). Result and reference
    must share connectivity (MismatchError otherwise)."""
    if isinstance(V, Mesh):
        result, reference = V, F
        if not isinstance(reference, Mesh) or V_ref is not None or F_ref is not None:
            raise TypeError("evaluate(result_mesh, reference_mesh) takes two Mesh objects")
        d = _core.evaluate(result.V, result.F, reference.V, reference.F)
        if result.path is not None and reference.path is not None:
            d = {"result": result.path, "reference": reference.path, **d}
        return d
    if F is None or V_ref is None or F_ref is None:
        raise TypeError("evaluate() takes V, F, V_ref, F_ref (or two Mesh objects)")
    return _core.evaluate(V, F, V_ref, F_ref)


def info(V, F=None) -> Dict[str, Any]:
    """Counts and topology of a mesh: the keys of `meshdenoise info --json` that come from the
    mesh, MeshReport's (vertices, faces, edges, boundary_edges, nonmanifold_edges,
    inconsistent_edges, components, component_scale_spread, non_orientable_components,
    degenerate_faces, thin_faces, folded_faces, far_vertices, unreferenced_vertices, mean_edge_length,
    bbox_diagonal), then the noise estimate's (noise_level, ... estimate_faces; None where the
    mesh is too small to measure). What each means is in include/meshdenoise/inspect.h and
    estimate.h, whose tables kMeshReportFields and kEstimateFields name them. Of note:
    component_scale_spread, the largest over the smallest mean edge length among components of
    50 faces or more (parameters are per mesh, so from 4x preset auto denoises such parts one
    by one); folded_faces, which denoise(..., unfold=...) repairs; estimate_faces, fewer than
    faces on a mesh of more than 250,000. info(mesh) of a Mesh read from a file adds the reader's
    keys (file, format, binary, polygons_read, non_triangles, welded_vertices): all of them."""
    V, F, mesh = _split_mesh(V, F, "info")
    d = _core.info(V, F)
    if mesh is not None and mesh.path is not None and mesh.report is not None:
        r = mesh.report
        d = {"file": mesh.path, "format": r["format"], "binary": r["binary"], **d,
             "polygons_read": r["polygons_read"], "non_triangles": r["non_triangles"],
             "welded_vertices": r["welded_vertices"], "attributes": r.get("attributes", {}),
             "notes": r.get("notes", {})}
    return d


def _meshio():
    try:
        import meshio  # noqa: PLC0415 (optional dependency)
    except ImportError:
        return None
    return meshio


def read(path) -> Mesh:
    """Reads a mesh with the library's readers (.obj .off .ply .stl), with everything the file
    holds in `.attributes` (read_mesh_data), or with meshio (python3-meshio) for other
    extensions when it is installed (positions and cells only, `.attributes` None).
    Raises IoError (an OSError)."""
    path = _os.fspath(path)
    ext = _os.path.splitext(path)[1].lower()
    meshio = None if ext in NATIVE_EXTENSIONS else _meshio()
    if meshio is None:
        V, F, report, attributes = _core.read(path)
        return Mesh(V, F, path, report, attributes)
    try:
        m = meshio.read(path)
    except Exception as e:  # meshio raises many kinds
        raise IoError(f"{path}: meshio could not read it: {e}") from e
    V = _np.ascontiguousarray(m.points, dtype=_np.float64)
    if V.ndim != 2 or V.shape[1] not in (2, 3):
        raise IoError(f"{path}: points of shape {V.shape}, expected (n, 3)")
    if V.shape[1] == 2:
        V = _np.hstack([V, _np.zeros((len(V), 1))])
    faces, polygons, non_triangles = [], 0, 0
    for block in m.cells:
        data = _np.asarray(block.data)
        if block.type == "triangle":
            faces.append(data)
            polygons += len(data)
        elif block.type == "quad" or block.type.startswith("polygon"):
            # fan from the first corner, as the library's readers do
            polygons += len(data)
            non_triangles += len(data)
            for k in range(1, data.shape[1] - 1):
                faces.append(data[:, [0, k, k + 1]])
    if not faces:
        raise IoError(f"{path}: no triangles or polygons (meshio cells: "
                      f"{', '.join(b.type for b in m.cells) or 'none'})")
    F = _np.ascontiguousarray(_np.vstack(faces), dtype=_np.int32)
    report = {"format": "meshio:" + ext.lstrip("."), "binary": False, "polygons_read": polygons,
              "non_triangles": non_triangles, "welded_vertices": 0,
              "attributes": {}, "notes": {}}
    return Mesh(V, F, path, report)


def write(path, mesh, F=None, binary=False, keep_normals=False) -> List[str]:
    """Writes a Mesh, or V and F, by extension: the library's writers (.obj .off .ply .stl;
    shortest round-trip digits, atomic rename; binary=True for PLY/STL), or meshio for other
    extensions when it is installed (also written to a temporary file and renamed).

    A Mesh read by md.read is written with its attributes, as `meshdenoise denoise` writes its
    output: polygons as polygons, colours, texture coordinates, groups, unknown PLY data, and the
    stored normals recomputed from V unless keep_normals=True. V and F (or a Mesh without
    attributes) are written bare. Returns what the format could not hold (e.g. ["texture
    coordinates (STL has none)"]), also issued as a DroppedAttributesWarning."""
    dropped = _write(path, mesh, F, binary, keep_normals)
    if dropped:
        _warnings.warn(f"{path}: dropped: {'; '.join(dropped)}", DroppedAttributesWarning,
                       stacklevel=2)
    return dropped


def _write(path, mesh, F, binary, keep_normals) -> List[str]:
    """write() without the warning: returns what was dropped (md.batch reports it per file)."""
    V, F, whole = _split_mesh(mesh, F, "write")
    attributes = whole.attributes if whole is not None else None
    path = _os.fspath(path)
    ext = _os.path.splitext(path)[1].lower()
    meshio = None if ext in NATIVE_EXTENSIONS else _meshio()
    if meshio is None:
        return _core.write(path, V, F, attributes, bool(binary), bool(keep_normals))
    # Check the arrays as the library would, then let meshio write.
    _core.info(V, F)
    directory, name = _os.path.split(path)
    tmp = _os.path.join(directory, f".{name}.tmp{_os.getpid()}{ext}")
    try:
        meshio.write(tmp, meshio.Mesh(_np.asarray(V, dtype=_np.float64),
                                      [("triangle", _np.asarray(F, dtype=_np.int64))]))
        _os.replace(tmp, path)
    except Exception as e:
        if _os.path.exists(tmp):
            _os.remove(tmp)
        raise IoError(f"{path}: meshio could not write it: {e}") from e
    return [f"{name} (meshio is given positions and triangles only)"
            for name, _, _ in (attributes.describe() if attributes is not None else [])]


def methods() -> List[Dict[str, Any]]:
    """Every method: name, title, presets [{name, doc}], normal_filter (has a vertex stage and
    works with filter_normals), parameters [{name, keyword, option, symbol, doc, unit, kind,
    range, choices, applies_when, default, preset_defaults}], from the library's tables. `name`
    is the JSON spelling (snake_case), `keyword` the keyword argument: the same but for
    reserved words, which take a trailing underscore (L0's lambda -> lambda_)."""
    return _copy.deepcopy(_docs.METHODS)


def presets(method) -> Dict[str, Dict[str, Any]]:
    """{preset name: every parameter's value} of a method ({} if it has none)."""
    for m in _docs.METHODS:
        if m["name"] == method:
            return {p["name"]: {q["name"]: q["preset_defaults"][p["name"]] for q in m["parameters"]}
                    for p in m["presets"]}
    raise InvalidParameterError(f"unknown method '{method}' (expected "
                                f"{', '.join(m['name'] for m in _docs.METHODS)})")


def shape(name, resolution) -> Mesh:
    """A generated test shape (the library's shapes.h): "cad_part" (the part of `meshdenoise
    demo`, resolution ~ faces per side), "cube", "icosphere" (subdivisions) or "plane_grid"."""
    V, F = _core.shape(name, int(resolution))
    return Mesh(V, F)


def from_open3d(mesh) -> Mesh:
    """(V, F) of an open3d.geometry.TriangleMesh as a Mesh (copies)."""
    from ._open3d import from_open3d as f
    return f(mesh)


def to_open3d(V, F=None):
    """An open3d.geometry.TriangleMesh of (V, F) or a Mesh (copies), with vertex normals."""
    from ._open3d import to_open3d as f
    return f(V, F)



def batch(inputs, output_dir, method="aso", preset=None, jobs=1, client=None, extension=None,
          binary=False, resume=True, status=None, **params):
    from ._batch import batch as run
    return run(inputs, output_dir, method=method, preset=preset, jobs=jobs, client=client,
               extension=extension, binary=binary, resume=resume, status=status, **params)


def _batch_doc():
    from ._batch import batch as run
    return run.__doc__


batch.__doc__ = _batch_doc()
