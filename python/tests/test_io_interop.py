"""read/write with the library's formats and meshio's, Open3D round trips, info and evaluate
against the CLI's --json."""
import json

import numpy as np
import pytest

from conftest import md, run_cli


@pytest.mark.parametrize("ext, binary", [(".obj", False), (".off", False), (".ply", False),
                                         (".ply", True), (".stl", False)])
def test_native_round_trip(tmp_path, noisy, ext, binary):
    V, F = noisy
    path = tmp_path / f"m{ext}"
    md.write(path, V, F, binary=binary)
    m = md.read(path)
    assert m.report["format"] == ext[1:] and m.report["binary"] == binary
    assert m.F.dtype == np.int32 and m.V.dtype == np.float64
    if ext == ".stl":  # a triangle soup, welded on reading: the same triangles
        assert np.array_equal(m.V[m.F], V[F])
    else:
        assert np.array_equal(m.V, V) and np.array_equal(m.F, F)
    V2, F2 = m  # a Mesh unpacks
    assert V2 is m.V and F2 is m.F
    md.write(tmp_path / f"again{ext}", m)  # and is accepted whole


def test_unknown_extension_without_meshio_route(tmp_path, noisy, monkeypatch):
    V, F = noisy
    monkeypatch.setattr(md, "_meshio", lambda: None)
    with pytest.raises(md.IoError):
        md.write(tmp_path / "m.vtk", V, F)


def test_meshio_round_trip(tmp_path, noisy):
    meshio = pytest.importorskip("meshio", reason="python3-meshio is not installed")
    V, F = noisy
    for ext in (".vtk", ".vtu"):
        path = tmp_path / f"m{ext}"
        md.write(path, V, F)
        assert meshio.read(path).points.shape == V.shape
        m = md.read(path)
        assert np.array_equal(m.V, V) and np.array_equal(m.F, F)
        assert m.report["format"] == "meshio:" + ext[1:]
    with pytest.raises(md.IoError):
        md.read(tmp_path / "missing.vtu")


def test_open3d_round_trip_and_denoise(noisy):
    o3d = pytest.importorskip("open3d", reason="python3-open3d is not installed")
    V, F = noisy
    mesh = md.to_open3d(V, F)
    assert isinstance(mesh, o3d.geometry.TriangleMesh) and mesh.has_vertex_normals()
    back = md.from_open3d(mesh)
    assert np.array_equal(back.V, V) and np.array_equal(back.F, F)
    r = md.denoise(back.V, back.F, iterations=3)
    assert np.array_equal(r.V, md.denoise(V, F, iterations=3).V)
    with pytest.raises(TypeError):
        md.from_open3d("not a mesh")


def test_info_has_the_clis_keys(tmp_path, noisy):
    V, F = noisy
    path = tmp_path / "m.ply"
    md.write(path, V, F)
    cli = json.loads(run_cli("info", path, "--json").stdout)
    assert md.info(md.read(path)) == cli
    from_arrays = md.info(V, F)
    reader_keys = {"file", "format", "binary", "polygons_read", "non_triangles", "welded_vertices",
                   "attributes", "notes"}
    assert from_arrays == {k: v for k, v in cli.items() if k not in reader_keys}


def test_evaluate_has_the_clis_keys(tmp_path, clean_and_noisy):
    (Vc, F), (Vn, _) = clean_and_noisy
    res, ref = tmp_path / "noisy.obj", tmp_path / "clean.obj"
    md.write(res, Vn, F)
    md.write(ref, Vc, F)
    cli = json.loads(run_cli("eval", res, "--reference", ref, "--json").stdout)
    assert md.evaluate(md.read(res), md.read(ref)) == cli
    assert md.evaluate(Vn, F, Vc, F) == {k: v for k, v in cli.items() if k not in ("result", "reference")}
    assert md.msae(Vn, F, Vc) == cli["msae"]
    assert md.ev2(Vn, F, Vc, F) == cli["ev2"]
    angles = md.face_normal_angles(Vn, F, Vc)
    assert angles.shape == (len(F),) and np.mean(angles**2) == pytest.approx(cli["msae"], rel=1e-12)


def test_add_noise_matches_cli(tmp_path, clean_and_noisy):
    (V, F), _ = clean_and_noisy
    src, out = tmp_path / "c.obj", tmp_path / "n.obj"
    md.write(src, V, F)
    run_cli("noise", src, "-o", out, "--level", "0.25", "--seed", "9", "--direction", "random",
            "--impulsive", "0.5")
    mine = md.add_noise(V, F, level=0.25, seed=9, direction="random", fraction=0.5)
    assert np.array_equal(md.read(out).V, mine)
    assert np.array_equal(md.add_noise(V, F, seed=3), md.add_noise(V, F, seed=3))
    assert not np.array_equal(md.add_noise(V, F, seed=3), md.add_noise(V, F, seed=4))
