"""md.denoise gives the CLI's result bitwise: the written mesh read back, and --json's numbers and
parameters, for every method; on a generated mesh always, on the shared fandisk-0.3 when present."""
import json

import numpy as np
import pytest

from conftest import md, pair, run_cli

METHODS = [m["name"] for m in md.methods()]
# Keyword spellings the CLI would take as --name VALUE, from the tables.
NON_DEFAULT = {"aso": {"alpha": 6.0, "vertex_update": "sun"}, "bnf-local": {"iterations": 3},
               "tv": {"alpha": 2.5}}


def cli_args(params):
    out = []
    for key, value in params.items():
        name = "--" + key.replace("_", "-")
        if isinstance(value, bool):
            if value:
                out.append(name)
        else:
            out += [name, repr(value) if isinstance(value, float) else str(value)]
    return out


def compare(tmp_path, V, F, method, params=None, preset="auto"):
    params = params or {}
    src = tmp_path / "in.obj"
    md.write(src, V, F)
    out = tmp_path / f"out-{method}.obj"
    args = ["denoise", src, "-o", out, "--method", method, "--json", *cli_args(params)]
    if preset:
        args += ["--preset", preset]
    j = json.loads(run_cli(*args).stdout)
    r = md.denoise(*md.read(src), method=method, preset=preset, **params)
    written = md.read(out)
    assert np.array_equal(written.V, r.V), f"{method}: V differs from the CLI's"
    assert np.array_equal(written.F, F)
    assert r.iterations == j["iterations"]
    assert r.residual == j["residual"]  # %.17g round-trips a double exactly
    assert r.parameters == j["parameters"]
    assert r.method == j["method"] and r.preset == j["preset"]
    for key in ("reoriented_faces", "non_orientable_components", "boundary_edges",
                "nonmanifold_edges", "components", "degenerate_faces", "unreferenced_vertices",
                "far_vertices", "held_out_faces"):
        assert getattr(r, key) == j[key], key
    assert (r.alpha_bbox is None and j["alpha_bbox"] is None) or r.alpha_bbox == j["alpha_bbox"]
    # The same stages (their times differ between runs) and the same counts but thread drops.
    assert list(r.stage_seconds) == list(j["stage_seconds"])
    assert all(s >= 0 for s in r.stage_seconds.values())
    same = lambda c: {k: v for k, v in c.items() if not k.endswith("thread drops")}
    assert same(r.stage_counts) == same(j["stage_counts"])
    return r


@pytest.mark.parametrize("method", METHODS)
def test_every_method_matches_cli_on_generated_mesh(tmp_path, noisy, method):
    compare(tmp_path, *noisy, method)


@pytest.mark.parametrize("method", sorted(NON_DEFAULT))
def test_keywords_match_cli_options(tmp_path, noisy, method):
    r = compare(tmp_path, *noisy, method, NON_DEFAULT[method])
    for key, value in NON_DEFAULT[method].items():
        assert r.parameters[key] == value


def test_preset_smooth_matches_cli(tmp_path, noisy):
    r = compare(tmp_path, *noisy, "aso", preset="smooth")
    expected = md.presets("aso")["smooth"]  # every value, applying or not
    unused = {k for k, v in r.parameters.items() if v is None}
    assert unused == {"huber_delta"}  # applies only with norm huber
    assert {k: v for k, v in r.parameters.items() if k not in unused} == \
        {k: v for k, v in expected.items() if k not in unused}


@pytest.mark.parametrize("method", ["aso", "bnf-local", "tv"])
def test_shared_pair_fandisk_matches_cli(tmp_path, method):
    d = pair("fandisk-0.3")
    mesh = md.read(d / "noisy.obj")
    out = tmp_path / "out.obj"
    j = json.loads(run_cli("denoise", d / "noisy.obj", "-o", out, "--method", method, "--json").stdout)
    r = md.denoise(mesh.V, mesh.F, method=method)
    assert np.array_equal(md.read(out).V, r.V)
    assert (r.iterations, r.residual, r.parameters) == (j["iterations"], j["residual"], j["parameters"])
    if method == "aso":  # and the metrics against the clean mesh, as `eval --json`
        clean = md.read(d / "clean.obj")
        e = json.loads(run_cli("eval", out, "--reference", d / "clean.obj", "--json").stdout)
        assert md.evaluate(md.read(out), clean) == e
        assert md.msae(r.V, mesh.F, clean.V) == e["msae"]
        assert md.ev2(r.V, mesh.F, clean.V, clean.F) == e["ev2"]


def test_auto_is_the_default_and_reports_its_estimates(tmp_path, noisy):
    V, F = noisy
    r = md.denoise(V, F, iterations=2)
    assert r.preset == "auto"
    est = md.info(V, F)
    assert r.auto["noise_level"] == est["noise_level"]
    assert r.auto["feature_score"] == est["feature_score"]
    assert "alpha" in r.auto["reason"]
    assert r.parameters["iterations"] == 2  # a keyword overrides one field of the auto choice
    # preset=None is the method's defaults (preset cad), without estimates.
    d = md.denoise(V, F, preset=None, iterations=2)
    assert d.auto is None and d.parameters["alpha"] == md.presets("aso")["cad"]["alpha"]
    # l0 with auto removes noise that its defaults leave (the rule sets lambda).
    assert md.denoise(V, F, method="l0").parameters["lambda"] != \
        md.denoise(V, F, method="l0", preset=None).parameters["lambda"]


def test_no_method_may_switch_as_the_cli_without_method(tmp_path):
    # A noisy cube of flat faces: with no method (CLI: no --method) auto leaves ASO for RHM, both
    # front ends alike; method="aso" (--method aso) keeps ASO.
    c = md.shape("cube", 8)
    V = md.add_noise(c.V, c.F, level=0.4, seed=2)
    src, out = tmp_path / "in.obj", tmp_path / "out.obj"
    md.write(src, V, c.F)
    j = json.loads(run_cli("denoise", src, "-o", out, "--json").stdout)
    r = md.denoise(*md.read(src))
    assert r.method == j["method"] == "rhm", r.auto["reason"]
    assert "method rhm instead of aso" in r.auto["reason"] and r.auto["reason"] == j["auto_reason"]
    assert np.array_equal(md.read(out).V, r.V)
    assert r.parameters == j["parameters"]
    pinned = md.denoise(*md.read(src), method="aso")
    assert pinned.method == "aso" and "method level" not in pinned.auto["reason"]
    # unfold, which every method has, does not pin the method (nor does --unfold).
    j_off = json.loads(run_cli("denoise", src, "-o", out, "--unfold", "off", "--json").stdout)
    off = md.denoise(*md.read(src), unfold="off")
    assert off.method == j_off["method"] == "rhm"
    assert off.parameters == j_off["parameters"] and off.parameters["unfold"] == "off"
    assert np.array_equal(md.read(out).V, off.V)
    assert md.denoise(*md.read(src), alpha=3).method == "aso"  # a method's own parameter pins


def bumpy_sphere_through_both(tmp_path, level, seed):
    # The noisy bumpy sphere (icosphere(4), radius 1 + 0.04 sin 12x sin 12y sin 12z) written to a
    # file, denoised with no flags by the CLI (--json) and by md.denoise: (src, out, json, result).
    s = md.shape("icosphere", 4)
    p = s.V
    V0 = p * (1 + 0.04 * np.sin(12 * p[:, :1]) * np.sin(12 * p[:, 1:2]) * np.sin(12 * p[:, 2:]))
    src, out = tmp_path / "in.obj", tmp_path / "out.obj"
    md.write(src, md.add_noise(V0, s.F, level=level, seed=seed), s.F)
    j = json.loads(run_cli("denoise", src, "-o", out, "--json").stdout)
    r = md.denoise(*md.read(src))
    assert r.auto["reason"] == j["auto_reason"]
    assert np.array_equal(md.read(out).V, r.V)
    assert r.parameters == j["parameters"]
    return src, out, j, r


def test_auto_low_pass_matches_the_cli(tmp_path):
    # At noise 0.35 (seed 2) SURE takes ASO's quadratic norm, a choice parameter among the
    # numbers auto sets; both front ends alike.
    _, _, j, r = bumpy_sphere_through_both(tmp_path, 0.35, 2)
    assert r.method == j["method"] == "aso"
    assert r.parameters["norm"] == j["parameters"]["norm"] == "quadratic", r.auto["reason"]
    assert "SURE of the vertex positions" in r.auto["reason"]


def test_auto_smooth_regime_switch_matches_the_cli(tmp_path):
    # At noise 0.15, below the method level's floor, the smooth regime runs bnf-global; both
    # front ends alike; method="aso" (or a keyword) keeps ASO.
    src, _, j, r = bumpy_sphere_through_both(tmp_path, 0.15, 5)
    assert r.method == j["method"] == "bnf-global", r.auto["reason"]
    assert "(method bnf-global instead of aso)" in r.auto["reason"]
    for pinned in (md.denoise(*md.read(src), method="aso"), md.denoise(*md.read(src), alpha=8.0)):
        assert pinned.method == "aso" and "bnf-global" not in pinned.auto["reason"]


def test_parts_far_apart_in_scale_match_the_cli(tmp_path):
    # Two noisy spheres, one 100x smaller: auto denoises them as two parts, each as if alone, in
    # both front ends; an explicit preset keeps the one mesh.
    s = md.shape("icosphere", 3)
    a = md.add_noise(s.V, s.F, level=0.3, seed=1)
    b = md.add_noise(s.V, s.F, level=0.3, seed=2)
    V = np.vstack([a, 0.01 * b + [5, 0, 0]])
    F = np.vstack([s.F, s.F + len(s.V)]).astype(np.int32)
    src, out = tmp_path / "two.ply", tmp_path / "out.ply"
    md.write(src, V, F, binary=True)
    j = json.loads(run_cli("denoise", src, "-o", out, "--binary", "--json").stdout)
    r = md.denoise(V, F)
    assert np.array_equal(md.read(out).V, r.V)
    assert [p["faces"] for p in r.auto["parts"]] == [p["faces"] for p in j["parts"]] == [1280, 1280]
    assert [p["parameters"] for p in r.auto["parts"]] == [p["parameters"] for p in j["parts"]]
    assert r.parameters == j["parameters"] and r.alpha_bbox == j["alpha_bbox"]
    alone = md.denoise(a, s.F)
    assert np.array_equal(r.V[:len(s.V)], alone.V)
    assert md.denoise(V, F, preset="cad").auto is None


def test_preset_defaults_matches_cli(tmp_path, noisy):
    r = compare(tmp_path, *noisy, "aso", preset="defaults")
    assert r.preset == "defaults" and r.parameters == md.denoise(*noisy, preset=None).parameters
    with pytest.raises(md.InvalidParameterError, match="'auto', 'cad', 'smooth', 'defaults' or None"):
        md.denoise(*noisy, preset="bogus")


def test_keywords_are_checked_before_the_auto_choice(noisy, monkeypatch):
    # The choice takes seconds on a large mesh: a typo or a bad value must not wait for it.
    def never(*args):
        raise AssertionError("choose_options ran before the keywords were checked")
    monkeypatch.setattr(md._core, "choose_options", never)
    with pytest.raises(TypeError, match="unexpected keyword argument 'alhpa'"):
        md.denoise(*noisy, alhpa=3)
    with pytest.raises(md.InvalidParameterError, match="alpha = -1 is out of range"):
        md.denoise(*noisy, alpha=-1)
    with pytest.raises(TypeError, match="unexpected keyword argument 'alhpa'"):
        md.filter_normals(*noisy, alhpa=3)


def test_filter_normals_refuses_the_vertex_stages_keywords(noisy):
    # It runs no vertex stage: such a keyword was reported in parameters and not used.
    with pytest.raises(md.InvalidParameterError, match="vertex_iterations belong to the vertex stage"):
        md.filter_normals(*noisy, preset=None, iterations=3, vertex_iterations=999)
    assert md.filter_normals(*noisy, preset=None, iterations=3).iterations <= 3
