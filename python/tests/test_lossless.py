"""md.read keeps everything the file holds (md.Attributes) and md.write writes it back, so that
md.write(out, mesh.with_vertices(r.V)) and md.batch give the bytes `meshdenoise denoise` and
`meshdenoise batch` write, on a PLY with colours, unknown properties and quads and an OBJ with
texture coordinates, normals, groups and materials."""
import json
import pathlib
import warnings

import numpy as np
import pytest

from conftest import md, run_cli


def quad_grid_ply(path, n=12, seed=3):
    """An n x n grid of noisy quads: vertex colours (uchar), an unknown float vertex property
    `quality`, an unknown uchar face property `flags`, a comment, ascii."""
    rng = np.random.default_rng(seed)
    ij = np.array([(i, j) for j in range(n + 1) for i in range(n + 1)], dtype=float)
    V = np.column_stack([ij, 0.05 * rng.standard_normal(len(ij))])
    quads = [(j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i)
             for j in range(n) for i in range(n)]
    lines = ["ply", "format ascii 1.0", "comment made by test_lossless", f"element vertex {len(V)}",
             "property double x", "property double y", "property double z",
             "property uchar red", "property uchar green", "property uchar blue",
             "property float quality", f"element face {len(quads)}",
             "property list uchar int vertex_indices", "property uchar flags", "end_header"]
    for k, (x, y, z) in enumerate(V):
        lines.append(f"{x!r} {y!r} {z!r} {k % 256} {(3 * k) % 256} 7 {k / 8}")
    for k, q in enumerate(quads):
        lines.append("4 " + " ".join(map(str, q)) + f" {k % 5}")
    pathlib.Path(path).write_text("\n".join(lines) + "\n")
    return V, quads


def textured_obj(path):
    """The generated part with per-vertex texture coordinates and normals on every corner, two
    groups with materials, an mtllib line and a comment."""
    V, F = md.shape("cad_part", 6)
    V = md.add_noise(V, F, level=0.3, seed=4)
    lines = ["# made by test_lossless", "mtllib part.mtl", "o part"]
    lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in V]
    lines += [f"vt {x * 0.1!r} {y * 0.1!r}" for x, y, _ in V]
    lines += ["vn 0 0 1", "vn 0 1 0"]
    half = len(F) // 2
    for k, f in enumerate(F):
        if k in (0, half):
            lines += [f"g side{k // half}", f"usemtl mat{k // half}", "s 1"]
        lines.append("f " + " ".join(f"{i + 1}/{i + 1}/{1 + k % 2}" for i in f))
    pathlib.Path(path).write_text("\n".join(lines) + "\n")
    return V, F


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("attributed")
    quad_grid_ply(d / "grid.ply")
    textured_obj(d / "part.obj")
    return d


def test_read_carries_the_attributes(inputs):
    grid = md.read(inputs / "grid.ply")
    a = grid.attributes
    n_quads = 144
    assert grid.F.shape == (2 * n_quads, 3)                      # fan-triangulated
    assert a.polygon_sizes.shape == (n_quads,) and (a.polygon_sizes == 4).all()
    corners, starts = a.polygons
    assert len(starts) == n_quads + 1 and corners[starts[1]:starts[2]].tolist() == [1, 2, 15, 14]
    assert a.vertex_colors.shape == (169, 3) and a.vertex_color_type == "uchar"
    assert a.vertex_colors[5].tolist() == [5, 15, 7]
    assert a.ply_properties == ["vertex quality", "face flags"]
    assert a.comments == ["made by test_lossless"]
    assert not a.vertex_colors.flags.writeable                   # read-only views
    assert a.texcoords.shape[0] == 0 and a.corner_texcoords.shape == (0,)
    names = [d[0] for d in a.describe()]
    assert names == list(grid.report["attributes"])              # info --json's list

    part = md.read(inputs / "part.obj")
    b = part.attributes
    assert b.texcoords.shape == (len(part.V), 2) and b.normals.shape == (2, 3)
    assert b.corner_texcoords.shape == (3 * len(part.F),)
    assert b.corner_texcoords[:3].tolist() == part.F[0].tolist()  # vt index = v index here
    assert b.corner_normals[:6].tolist() == [0, 0, 0, 1, 1, 1]
    assert b.obj_statements[:4] == ["# made by test_lossless", "mtllib part.mtl", "o part", "g side0"]
    assert "usemtl mat1" in b.obj_statements


@pytest.mark.parametrize("name, binary", [("grid.ply", False), ("grid.ply", True), ("part.obj", False)])
def test_write_of_a_denoised_mesh_is_the_clis_output_bytewise(tmp_path, inputs, name, binary):
    src = inputs / name
    cli_out = tmp_path / ("cli-" + name)
    run_cli("denoise", src, "-o", cli_out, "--iterations", "10", "--quiet", *(["--binary"] if binary else []))
    mesh = md.read(src)
    r = md.denoise(mesh.V, mesh.F, iterations=10)
    out = tmp_path / name
    assert md.write(out, mesh.with_vertices(r.V), binary=binary) == []
    assert out.read_bytes() == cli_out.read_bytes()
    # --keep-normals and --strip have their equivalents
    run_cli("denoise", src, "-o", cli_out, "--iterations", "10", "--quiet", "--keep-normals")
    md.write(out, mesh.with_vertices(r.V), keep_normals=True)
    assert out.read_bytes() == cli_out.read_bytes()
    run_cli("denoise", src, "-o", cli_out, "--iterations", "10", "--quiet", "--strip")
    md.write(out, r.V, mesh.F)
    assert out.read_bytes() == cli_out.read_bytes()


def test_round_trip_without_changes_is_lossless(tmp_path, inputs):
    for name in ("grid.ply", "part.obj"):
        mesh = md.read(inputs / name)
        md.write(tmp_path / name, mesh, keep_normals=True)
        again = md.read(tmp_path / name)
        assert np.array_equal(again.V, mesh.V) and np.array_equal(again.F, mesh.F)
        assert again.attributes.describe() == mesh.attributes.describe()
        md.write(tmp_path / ("2" + name), again, keep_normals=True)
        assert (tmp_path / ("2" + name)).read_bytes() == (tmp_path / name).read_bytes()


def test_what_a_format_cannot_hold_is_reported_as_the_cli_does(tmp_path, inputs):
    mesh = md.read(inputs / "part.obj")
    p = run_cli("denoise", inputs / "part.obj", "-o", tmp_path / "cli.stl", "--iterations", "2", "--quiet")
    r = md.denoise(mesh.V, mesh.F, iterations=2)
    with pytest.warns(md.DroppedAttributesWarning) as w:
        dropped = md.write(tmp_path / "py.stl", mesh.with_vertices(r.V))
    assert dropped and all(d in p.stderr for d in dropped), (dropped, p.stderr)
    assert f"{tmp_path / 'py.stl'}: dropped: " in str(w[0].message)
    assert (tmp_path / "py.stl").read_bytes() == (tmp_path / "cli.stl").read_bytes()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert md.write(tmp_path / "bare.stl", r.V, mesh.F) == []  # nothing to drop


def test_attributes_that_do_not_fit_the_faces_are_an_io_error(tmp_path, inputs):
    mesh = md.read(inputs / "grid.ply")
    with pytest.raises(md.IoError, match="grid.ply"):
        md.write(tmp_path / "grid.ply", md.Mesh(mesh.V, mesh.F[:-2], attributes=mesh.attributes))


@pytest.mark.parametrize("extra", [[], ["--extension", ".ply"], ["--binary", "--extension", ".ply"]])
def test_batch_writes_the_clis_bytes(tmp_path, inputs, extra):
    run_cli("batch", inputs, "-o", tmp_path / "cli", "--iterations", "12", "--quiet", *extra)
    kw = {"extension": ".ply"} if "--extension" in extra else {}
    s = md.batch(inputs, tmp_path / "py", iterations=12, binary="--binary" in extra, **kw)
    assert s["done"] == 2 and s["failed"] == 0
    names = sorted(p.name for p in (tmp_path / "cli").iterdir() if p.suffix in (".ply", ".obj"))
    assert len(names) == 2
    for name in names:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    summary = json.loads((tmp_path / "cli" / "batch-summary.json").read_text())
    cli = {f["input"]: f for f in summary["files"]}
    for f in s["files"]:
        assert f["dropped"] == cli[f["input"]]["dropped"]
    if kw:  # OBJ to PLY: what PLY cannot hold is named in the status
        part = next(f for f in s["files"] if f["input"].endswith("part.obj"))
        assert part["dropped"]
