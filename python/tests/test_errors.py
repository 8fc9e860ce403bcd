"""Error types and messages: the library's exceptions as Python classes, its messages unchanged
(the ones the CLI prints), TypeErrors for keywords and Python types."""
import numpy as np
import pytest

from conftest import md, run_cli


def test_exception_hierarchy():
    assert issubclass(md.IoError, OSError) and issubclass(md.IoError, md.Error)
    for cls in (md.InvalidMeshError, md.InvalidParameterError, md.MismatchError):
        assert issubclass(cls, ValueError) and issubclass(cls, md.Error)
    assert md.IoError.__module__ == "meshdenoise"


@pytest.mark.parametrize("keyword, value, option", [
    ("alpha", -1.0, "--alpha"), ("iterations", 0, "--iterations"), ("sigma", 2000.0, "--sigma"),
    ("vertex_update", "fast", "--vertex-update"), ("iterations", 2.5, "--iterations"),
])
def test_out_of_range_is_a_value_error_with_the_clis_message(tmp_path, noisy, keyword, value, option):
    V, F = noisy
    with pytest.raises(md.InvalidParameterError) as e:
        md.denoise(V, F, **{keyword: value})
    assert isinstance(e.value, ValueError)
    message = str(e.value)
    assert message.startswith(f"aso: {option[2:]} ")
    src = tmp_path / "in.obj"
    md.write(src, V, F)
    p = run_cli("denoise", src, "-o", tmp_path / "o.obj", option, value, check=False)
    if keyword == "vertex_update":  # the CLI's own choice check speaks first
        assert p.returncode == 2
    else:
        assert p.returncode == 2 and message in p.stderr, p.stderr


def test_unknown_keyword_is_a_type_error_naming_the_methods_keywords(noisy):
    V, F = noisy
    with pytest.raises(TypeError) as e:
        md.denoise(V, F, method="aso", sigma_s=0.3)
    message = str(e.value)
    keywords = [p["keyword"] for p in md.methods()[0]["parameters"]]
    assert "unexpected keyword argument 'sigma_s' for method 'aso'" in message
    assert "(its keywords: " + ", ".join(keywords) + ")" in message
    assert "is a parameter of method bnf-local, bnf-global" in message
    with pytest.raises(TypeError, match="'nonsense'"):
        md.denoise(V, F, nonsense=1)
    with pytest.raises(TypeError, match="'vertex-update'|unexpected keyword"):
        md.denoise(V, F, **{"vertex-update": "sun"})  # the CLI spelling is not a keyword


@pytest.mark.parametrize("keyword, value, expected", [
    ("alpha", "4", "takes a float"), ("alpha", True, "takes a float"), ("iterations", "7", "takes an int"),
    ("fixed_weights", 1, "takes a bool"), ("vertex_update", 1, "takes a str"),
])
def test_wrong_python_type_is_a_type_error(noisy, keyword, value, expected):
    V, F = noisy
    with pytest.raises(TypeError, match=f"aso: {keyword} {expected}"):
        md.denoise(V, F, **{keyword: value})


def test_numpy_scalars_are_accepted(noisy):
    V, F = noisy
    r = md.denoise(V, F, alpha=np.float64(5), iterations=np.int32(3), fixed_weights=np.bool_(True))
    assert r.parameters["alpha"] == 5.0 and r.parameters["iterations"] == 3
    assert r.parameters["fixed_weights"] is True


def test_parameter_that_does_not_apply_is_rejected_like_the_cli(noisy):
    V, F = noisy
    with pytest.raises(md.InvalidParameterError,
                       match=r"aso: vertex_fidelity applies only with vertex_update='zhang'"):
        md.denoise(V, F, vertex_update="sun", vertex_fidelity=0.01)
    r = md.denoise(V, F, vertex_update="sun", iterations=2)
    assert r.parameters["vertex_fidelity"] is None  # as `denoise --json` reports it


def test_none_keeps_the_presets_value(noisy):
    V, F = noisy
    r = md.denoise(V, F, preset="smooth", alpha=None, iterations=2)
    assert r.parameters["alpha"] == md.presets("aso")["smooth"]["alpha"]


def test_unknown_method_and_preset(noisy):
    V, F = noisy
    with pytest.raises(md.InvalidParameterError, match="unknown method 'gnf' \\(expected aso, "):
        md.denoise(V, F, method="gnf")
    with pytest.raises(md.InvalidParameterError, match="unknown preset 'organic' for method 'aso' "
                       "\\(expected 'auto', 'cad', 'smooth', 'defaults' or None"):
        md.denoise(V, F, preset="organic")
    with pytest.raises(md.InvalidParameterError, match="unknown preset 'cad' for method 'tv' "
                       "\\(expected 'auto', 'defaults' or None"):
        md.denoise(V, F, method="tv", preset="cad")
    with pytest.raises(md.InvalidParameterError, match="has no normal-filtering stage"):
        md.filter_normals(V, F, method="l0")


def test_invalid_mesh(noisy):
    V, F = noisy
    bad = F.copy()
    bad[3, 1] = len(V) + 5
    with pytest.raises(md.InvalidMeshError):
        md.denoise(V, bad)
    Vnan = V.copy()
    Vnan[0, 0] = np.nan
    with pytest.raises(ValueError):
        md.denoise(Vnan, F)


def test_io_error_is_an_os_error(tmp_path):
    with pytest.raises(OSError) as e:
        md.read(tmp_path / "missing.obj")
    assert isinstance(e.value, md.IoError) and "missing.obj" in str(e.value)
    (tmp_path / "broken.off").write_text("OFF\n3 1 0\n0 0 0\n")
    with pytest.raises(md.IoError, match="broken.off"):
        md.read(tmp_path / "broken.off")


@pytest.mark.parametrize("name, text", [
    ("broken.off", "OFF\n3 1 0\n0 0 0\n"), ("nan.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
    ("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"), ("empty.ply", ""), ("m.xyz", "1 2 3\n"),
])
def test_io_error_message_is_the_clis(tmp_path, monkeypatch, name, text):
    monkeypatch.setattr(md, "_meshio", lambda: None)  # .xyz: the library's own message
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(md.IoError) as e:
        md.read(path)
    p = run_cli("info", path, check=False)
    assert p.returncode == 1 and str(e.value) in p.stderr, (str(e.value), p.stderr)
    assert str(path) in str(e.value)


def test_mismatch_and_noise_errors(noisy):
    V, F = noisy
    with pytest.raises(md.MismatchError, match="do not share connectivity: 236 vs 237 vertices"
                       if len(V) == 236 else "vertices"):
        md.evaluate(V, F, np.vstack([V, [[0.0, 0.0, 0.0]]]), F)
    with pytest.raises(md.MismatchError, match="do not share connectivity: face 0 differs"):
        md.evaluate(V, F, V, np.ascontiguousarray(F[::-1]))
    with pytest.raises(md.MismatchError):
        md.update_vertices(V, F, np.zeros((len(F) - 1, 3)))
    with pytest.raises(md.InvalidParameterError, match="noise level"):
        md.add_noise(V, F, level=-1)
    with pytest.raises(md.InvalidParameterError, match="direction"):
        md.add_noise(V, F, direction="sideways")
    with pytest.raises(TypeError, match="seed"):
        md.add_noise(V, F, seed=1.5)
    with pytest.raises(TypeError, match="update_vertices\\(\\) got an unexpected keyword argument 'alpha'"):
        md.update_vertices(V, F, np.zeros((len(F), 3)), alpha=3.0)


def test_reserved_word_parameters_take_a_trailing_underscore(noisy):
    V, F = noisy
    l0 = next(m for m in md.methods() if m["name"] == "l0")
    p = next(p for p in l0["parameters"] if p["name"] == "lambda")
    assert p["keyword"] == "lambda_"
    r = md.denoise(V, F, method="l0", lambda_=0.05)
    assert r.parameters["lambda"] == 0.05  # parameters keep the JSON spelling
    assert md.denoise(V, F, method="l0", **{"lambda": 0.05}).parameters == r.parameters
    with pytest.raises(TypeError, match="its keywords: lambda_, beta_min"):
        md.denoise(V, F, method="l0", lamda=0.05)


def test_huge_integers_are_out_of_range_not_overflow(noisy):
    V, F = noisy
    with pytest.raises(md.InvalidParameterError, match="aso: iterations = 1e30 is out of range"):
        md.denoise(V, F, iterations=10**30)
