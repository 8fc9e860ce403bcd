#!/usr/bin/python3
"""Runs Open3D and VTK smoothing filters for `meshdenoise bench` (tools/bench/src/peer_process.cpp).

    peer_driver.py check open3d|vtk     exit 0 when the module imports, 3 (and why) otherwise
    peer_driver.py serve open3d|vtk     one request per stdin line, one answer per stdout line

A request is tab-separated: PEER, input PLY, output PLY, then key=value parameters (the full list,
from the harness's peer table: no defaults live here). The answer is "ok SECONDS CPU_SECONDS" or
"error MESSAGE": time.perf_counter() and time.process_time() around the filter call alone;
reading, writing, building the library's mesh object and the imports are outside it. The module
is imported once per process, which serves every run of one bench worker thread. One OpenMP
thread, like the harness's own runs.
"""
import os
import sys
import tempfile
import time

os.environ["OMP_NUM_THREADS"] = "1"

import numpy as np

PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "<i2",
             "int16": "<i2", "ushort": "<u2", "uint16": "<u2", "int": "<i4", "int32": "<i4",
             "uint": "<u4", "uint32": "<u4", "float": "<f4", "float32": "<f4",
             "double": "<f8", "float64": "<f8"}


def read_ply(path):
    """(V float64 #V x 3, F int32 #F x 3) from a binary little-endian triangle PLY."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply\n") or end < 0:
        raise ValueError(f"{path}: not a PLY file")
    elements = []
    for line in data[:end].decode("ascii").splitlines()[1:]:
        w = line.split()
        if not w or w[0] == "comment":
            continue
        if w[0] == "format" and w[1] != "binary_little_endian":
            raise ValueError(f"{path}: format {w[1]} (expected binary_little_endian)")
        if w[0] == "element":
            elements.append((w[1], int(w[2]), []))
        elif w[0] == "property":
            elements[-1][2].append(w[1:])
    pos = end + len(b"end_header\n")
    V = F = None
    for name, count, props in elements:
        if name == "face":
            if len(props) != 1 or props[0][0] != "list":
                raise ValueError(f"{path}: face element must be one list property")
            dt = np.dtype([("n", PLY_TYPES[props[0][1]]), ("i", PLY_TYPES[props[0][2]], 3)])
            rec = np.frombuffer(data, dtype=dt, count=count, offset=pos)
            if np.any(rec["n"] != 3):
                raise ValueError(f"{path}: not a triangle mesh")
            F = rec["i"].astype(np.int32)
        else:
            dt = np.dtype([(p[1], PLY_TYPES[p[0]]) for p in props])
            rec = np.frombuffer(data, dtype=dt, count=count, offset=pos)
            if name == "vertex":
                V = np.stack([rec["x"], rec["y"], rec["z"]], axis=1).astype(np.float64)
        pos += count * dt.itemsize
    if V is None or F is None:
        raise ValueError(f"{path}: no vertex or face element")
    return V, F


def write_ply(path, V, F):
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty double x\n"
              "property double y\nproperty double z\nelement face %d\n"
              "property list uchar int vertex_indices\nend_header\n" % (len(V), len(F)))
    rec = np.zeros(len(F), dtype=[("n", "u1"), ("i", "<i4", 3)])
    rec["n"] = 3
    rec["i"] = F
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(np.ascontiguousarray(V, dtype="<f8").tobytes())
        f.write(rec.tobytes())


def load(tool):
    if tool == "open3d":
        import open3d
        open3d.utility.set_verbosity_level(open3d.utility.VerbosityLevel.Error)
        return open3d
    if tool == "vtk":
        from vtkmodules import vtkCommonCore, vtkCommonDataModel, vtkFiltersCore
        from vtkmodules.util import numpy_support
        return (vtkCommonCore, vtkCommonDataModel, vtkFiltersCore, numpy_support)
    raise ValueError(f"unknown tool {tool}")


def run_open3d(o3d, peer, V, F, p):
    mesh = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(V), o3d.utility.Vector3iVector(F))
    iterations = int(p["iterations"])
    t0, c0 = time.perf_counter(), time.process_time()
    if peer == "open3d-taubin":
        out = mesh.filter_smooth_taubin(number_of_iterations=iterations,
                                        lambda_filter=p["lambda"], mu=p["mu"])
    elif peer == "open3d-laplacian":
        out = mesh.filter_smooth_laplacian(number_of_iterations=iterations,
                                           lambda_filter=p["lambda"])
    elif peer == "open3d-simple":
        out = mesh.filter_smooth_simple(number_of_iterations=iterations)
    else:
        raise ValueError(f"unknown peer {peer}")
    seconds = (time.perf_counter() - t0, time.process_time() - c0)
    return np.asarray(out.vertices), np.asarray(out.triangles), seconds


def run_vtk(mods, peer, V, F, p):
    core, model, filters, nps = mods
    points = core.vtkPoints()
    points.SetData(nps.numpy_to_vtk(np.ascontiguousarray(V), deep=True))
    cells = model.vtkCellArray()
    offsets = np.arange(0, 3 * len(F) + 1, 3, dtype=np.int64)
    cells.SetData(nps.numpy_to_vtkIdTypeArray(offsets, deep=True),
                  nps.numpy_to_vtkIdTypeArray(F.astype(np.int64).ravel(), deep=True))
    poly = model.vtkPolyData()
    poly.SetPoints(points)
    poly.SetPolys(cells)
    f = filters.vtkWindowedSincPolyDataFilter()
    f.SetInputData(poly)
    f.SetNumberOfIterations(int(p["iterations"]))
    f.SetPassBand(p["pass-band"])
    if peer == "vtk-sinc-features":
        f.FeatureEdgeSmoothingOn()
        f.SetFeatureAngle(p["feature-angle"])
        f.SetEdgeAngle(p["edge-angle"])
    elif peer != "vtk-sinc":
        raise ValueError(f"unknown peer {peer}")
    # The filter reports failure (pass-band too small: "An optimal offset for the smoothing filter
    # could not be found") by printing to stdout, not by an exception: capture fd 1 during the call
    # and fail the run on anything it printed.
    log = core.vtkStringOutputWindow()
    core.vtkOutputWindow.SetInstance(log)
    with tempfile.TemporaryFile() as said:
        saved = os.dup(1)
        os.dup2(said.fileno(), 1)
        try:
            t0, c0 = time.perf_counter(), time.process_time()
            f.Update()
            seconds = (time.perf_counter() - t0, time.process_time() - c0)
        finally:
            os.dup2(saved, 1)
            os.close(saved)
        said.seek(0)
        text = said.read().decode(errors="replace") + log.GetOutput()
    if text.strip() or f.GetErrorCode():
        raise ValueError("VTK: " + (" ".join(text.split()) or "filter failed"))
    out = f.GetOutput()
    Vo = nps.vtk_to_numpy(out.GetPoints().GetData()).astype(np.float64)
    polys = out.GetPolys()
    conn = nps.vtk_to_numpy(polys.GetConnectivityArray())
    offs = nps.vtk_to_numpy(polys.GetOffsetsArray())
    if np.any(np.diff(offs) != 3):
        raise ValueError("VTK returned non-triangle cells")
    return Vo, conn.reshape(-1, 3), seconds


def serve(tool):
    # Answers go to a private copy of stdout; fd 1 becomes stderr, so whatever a native library
    # prints to stdout (VTK's output window, Open3D's warnings) cannot desynchronise the protocol.
    answers = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    mod = load(tool)
    for line in sys.stdin:
        fields = line.rstrip("\n").split("\t")
        try:
            peer, src, dst = fields[:3]
            p = {}
            for kv in fields[3:]:
                k, v = kv.split("=", 1)
                p[k] = float(v)
            V, F = read_ply(src)
            run = run_open3d if tool == "open3d" else run_vtk
            Vo, Fo, seconds = run(mod, peer, V, F, p)
            write_ply(dst, Vo, Fo)
            answer = "ok %.9g %.9g" % seconds
        except Exception as e:  # the harness reports it as the run's error
            answer = "error " + (" ".join(str(e).split()) or type(e).__name__)
        answers.write(answer + "\n")
        answers.flush()


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in ("check", "serve"):
        sys.stderr.write(__doc__)
        return 2
    if sys.argv[1] == "check":
        try:
            load(sys.argv[2])
        except Exception as e:
            print(f"{sys.argv[2]}: {e}")
            return 3
        return 0
    serve(sys.argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())
