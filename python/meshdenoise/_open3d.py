"""Open3D interop (python3-open3d): meshes to and from open3d.geometry.TriangleMesh."""
from __future__ import annotations

import numpy as np


def _o3d():
    try:
        import open3d  # noqa: PLC0415 (optional dependency)
    except ImportError as e:
        raise ImportError("meshdenoise.from_open3d/to_open3d need Open3D "
                          "(Debian: apt-get install python3-open3d)") from e
    return open3d


def from_open3d(mesh):
    from . import Mesh
    o3d = _o3d()
    if not isinstance(mesh, o3d.geometry.TriangleMesh):
        raise TypeError(f"from_open3d takes an open3d.geometry.TriangleMesh, got {type(mesh).__name__}")
    V = np.asarray(mesh.vertices, dtype=np.float64).reshape(-1, 3).copy()
    F = np.asarray(mesh.triangles, dtype=np.int32).reshape(-1, 3).copy()
    return Mesh(V, F)


def to_open3d(V, F=None):
    from . import Mesh
    if isinstance(V, Mesh):
        if F is not None:
            raise TypeError("to_open3d takes a Mesh or V and F, not both")
        V, F = V.V, V.F
    if F is None:
        raise TypeError("to_open3d: F is missing (pass V and F, or a Mesh)")
    o3d = _o3d()
    V = np.asarray(V)
    F = np.asarray(F)
    if V.dtype != np.float64 or V.ndim != 2 or V.shape[1] != 3:
        raise TypeError(f"V must be a numpy float64 array of shape (n, 3), got {V.dtype} {V.shape}")
    if F.dtype not in (np.int32, np.int64) or F.ndim != 2 or F.shape[1] != 3:
        raise TypeError(f"F must be a numpy int32 or int64 array of shape (m, 3), got {F.dtype} {F.shape}")
    mesh = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(np.ascontiguousarray(V)),
                                     o3d.utility.Vector3iVector(np.ascontiguousarray(F, dtype=np.int32)))
    mesh.compute_vertex_normals()
    return mesh
