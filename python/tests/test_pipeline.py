"""filter_normals + update_vertices are denoise()'s two stages, bitwise."""
import numpy as np
import pytest

from conftest import md

NORMAL_FILTERS = [m["name"] for m in md.methods() if m["normal_filter"]]


@pytest.mark.parametrize("method", NORMAL_FILTERS)
def test_two_stages_equal_denoise(noisy, method):
    V, F = noisy
    whole = md.denoise(V, F, method=method, unfold="off")
    n = md.filter_normals(V, F, method=method)
    assert np.array_equal(n.normals, whole.normals)
    assert n.iterations == whole.iterations and n.residual == whole.residual
    assert n.parameters == whole.parameters  # unfold off in both: filter_normals never repairs
    vertex = {k: v for k, v in whole.parameters.items() if k.startswith("vertex_") and v is not None}
    v = md.update_vertices(V, F, n.normals, **vertex)
    assert np.array_equal(v.V, whole.V)


@pytest.mark.parametrize("method", NORMAL_FILTERS)
def test_auto_is_its_method_between_two_fold_repairs(method):
    clean = md.shape("icosphere", 3)
    V = md.add_noise(clean.V, clean.F, 0.4, direction="random")
    F = clean.F
    whole = md.denoise(V, F, method=method)
    assert whole.parameters["unfold"] == "both"  # auto's
    pre = md.unfold(V, F)
    assert pre.moved_vertices > 0
    chosen = {k: v for k, v in whole.parameters.items()
              if v is not None and k != "unfold" and not k.startswith("vertex_")}
    n = md.filter_normals(pre.V, F, method=method, preset=None, **chosen)
    assert np.array_equal(n.normals, whole.normals)
    vertex = {k: v for k, v in whole.parameters.items() if k.startswith("vertex_") and v is not None}
    v = md.update_vertices(pre.V, F, n.normals, **vertex)
    assert np.array_equal(md.unfold(v.V, F).V, whole.V)


def test_unfold_before_and_after_is_unfold_around_the_method():
    clean = md.shape("icosphere", 3)
    V = md.add_noise(clean.V, clean.F, 0.5, direction="random")
    F = clean.F
    pre = md.unfold(V, F)
    assert pre.folded_faces > 0 and pre.moved_vertices > 0
    both = md.denoise(V, F, method="aso", preset="cad", unfold="both")
    assert both.unfold_input == {k: getattr(pre, k) for k in ("folded_faces", "folded_faces_left",
                                                             "moved_vertices", "rounds")}
    plain = md.denoise(pre.V, F, method="aso", preset="cad", unfold="off")
    assert plain.unfold_input is None and plain.unfold_output is None
    post = md.unfold(plain.V, F)
    assert both.unfold_output["folded_faces"] == post.folded_faces
    assert np.array_equal(post.V, both.V)
    with pytest.raises(md.InvalidParameterError, match="unfold applies to denoise"):
        md.filter_normals(V, F, unfold="both")
    # Faces wound against their neighbours are oriented first, as denoise() does.
    G = F.copy()
    G[::5] = G[::5, ::-1]
    pre_g = md.unfold(V, G)
    assert pre_g.reoriented_faces > 0 and pre_g.folded_faces == pre.folded_faces
    both_g = md.denoise(V, G, method="aso", preset="cad", unfold="both")
    plain_g = md.denoise(pre_g.V, G, method="aso", preset="cad", unfold="off")
    assert np.array_equal(md.unfold(plain_g.V, G).V, both_g.V)
    assert np.array_equal(plain_g.normals, both_g.normals)
    # Nothing folded, nothing moved: the same array back.
    same = md.unfold(clean.V, F)
    assert same.folded_faces == 0 and np.array_equal(same.V, clean.V)


def test_inconsistent_winding_is_handled_like_denoise(noisy):
    V, F = noisy
    F = F.copy()
    F[::7] = F[::7, ::-1]  # flip every seventh face
    # filter_normals is ASO's stage (no method switch), without auto's fold repair
    whole = md.denoise(V, F, method="aso", unfold="off")
    assert whole.reoriented_faces > 0
    n = md.filter_normals(V, F)
    assert n.reoriented_faces == whole.reoriented_faces
    assert np.array_equal(n.normals, whole.normals)
    assert np.array_equal(md.update_vertices(V, F, n.normals).V, whole.V)


def test_position_methods_have_no_normals(noisy):
    V, F = noisy
    for method in ("l0", "rhm"):
        r = md.denoise(V, F, method=method)
        assert r.normals is None and r.V.shape == V.shape


def test_update_vertices_keywords_and_defaults(noisy):
    V, F = noisy
    n = md.filter_normals(V, F).normals
    r = md.update_vertices(V, F, n, vertex_update="sun", vertex_iterations=3)
    assert r.parameters == {"vertex_update": "sun", "vertex_iterations": 3, "vertex_fidelity": None,
                            "vertex_solver": None}
    assert r.iterations == 3
    with pytest.raises(md.InvalidParameterError, match="vertex_fidelity applies only with"):
        md.update_vertices(V, F, n, vertex_update="sun", vertex_fidelity=0.1)
    with pytest.raises(md.InvalidParameterError, match="vertex_solver applies only with"):
        md.update_vertices(V, F, n, vertex_update="sun", vertex_solver="cg")
    with pytest.raises(md.InvalidParameterError, match="vertex-iterations"):
        md.update_vertices(V, F, n, vertex_iterations=0)


def test_auto_on_a_mesh_too_small_to_measure_uses_the_defaults():
    # A tetrahedron: no vertex has five neighbours, so there is no noise estimate.
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]])
    F = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]], dtype=np.int32)
    for method in ("aso", "l0"):
        r = md.denoise(V, F, method=method)
        assert r.auto["noise_level"] is None and "no noise estimate" in r.auto["reason"]
        plain = md.denoise(V, F, method=method, preset=None)
        assert np.array_equal(r.V, plain.V)


def test_auto_takes_the_global_bilateral_filter_on_an_organic_mesh_above_the_floor():
    # From noise 0.25 up, SURE also judges bnf-global (docs/methods/auto.md, "bnf-global above
    # the floor"): on the shared bunny at 0.4 it beats the quadratic norm SURE took before
    # (measured: 23.9e-3 against 34.0e-3 rad^2).
    from conftest import DATA
    path = DATA / "clean" / "bunny.obj"
    if not path.exists():
        pytest.skip(f"shared mesh {path} is absent")
    clean = md.read(path)
    N = md.add_noise(clean.V, clean.F, 0.4, seed=1)
    r = md.denoise(N, clean.F)
    assert r.method == "bnf-global", r.auto["reason"]
    assert "SURE" in r.auto["reason"] and "(method bnf-global instead of aso)" in r.auto["reason"]
    low_pass = md.denoise(N, clean.F, method="aso", preset="smooth", norm="quadratic", alpha=1,
                          sigma=1, unfold=r.parameters["unfold"])
    assert md.msae(r.V, clean.F, clean.V) < 0.8 * md.msae(low_pass.V, clean.F, clean.V)
