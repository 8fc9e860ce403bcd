"""The type stub and the docstrings come from the library's parameter tables."""
import ast
import pathlib

from conftest import BUILD, REPO, md
from meshdenoise import _stubgen

COMMITTED = REPO / "python" / "meshdenoise" / "__init__.pyi"


def test_committed_stub_equals_the_generated_one():
    assert COMMITTED.read_text() == _stubgen.generate(), \
        "python/meshdenoise/__init__.pyi is stale: run scripts/update-python-stub.sh"


def test_build_generates_the_same_stub():
    built = BUILD / "python" / "generated" / "__init__.pyi"
    if built.exists():
        assert built.read_text() == COMMITTED.read_text()


def test_stub_parses_and_has_every_methods_keywords():
    tree = ast.parse(COMMITTED.read_text())
    overloads = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and node.name in ("denoise", "filter_normals"):
            method = next(a for a in node.args.args if a.arg == "method")
            ann = method.annotation  # Literal['x'], or Optional[Literal['aso']] (None: may switch)
            if isinstance(ann.slice, ast.Subscript):
                ann = ann.slice
            name = ast.literal_eval(ann.slice)
            overloads.setdefault(node.name, {})[name] = [a.arg for a in node.args.kwonlyargs]
    # filter_normals runs no vertex stage and no fold repair, and refuses their keywords.
    stage = {p["keyword"] for p in md._docs.VERTEX_PARAMETERS} | {"unfold"}
    for m in md.methods():
        keywords = [p["keyword"] for p in m["parameters"]]
        assert overloads["denoise"][m["name"]] == keywords
        if m["normal_filter"]:
            assert overloads["filter_normals"][m["name"]] == [k for k in keywords if k not in stage]


def test_docstrings_describe_every_parameter_from_the_tables():
    for m in md.methods():
        for p in m["parameters"]:
            assert f"{p['keyword']} : " in md.denoise.__doc__
            assert p["doc"] in md.denoise.__doc__
            if p["range"]:
                assert p["range"]["text"] in md.denoise.__doc__
    for p in md._docs.VERTEX_PARAMETERS:
        assert p["doc"] in md.update_vertices.__doc__
