"""md.methods() and md.presets() are the library's tables, as `meshdenoise methods --json`."""
import json

from conftest import md, run_cli


def test_methods_are_the_clis():
    cli = [json.loads(line) for line in run_cli("methods", "--json").stdout.splitlines()]
    mine = md.methods()
    assert [m["name"] for m in mine] == [c["method"] for c in cli]
    for m, c in zip(mine, cli):
        assert m["title"] == c["title"]
        assert ",".join(p["name"] for p in m["presets"]) == c["presets"]
        table = {k: v for k, v in c.items() if isinstance(v, dict)}
        assert [p["name"] for p in m["parameters"]] == list(table)
        for p in m["parameters"]:
            q = table[p["name"]]
            assert (p["symbol"], p["doc"], p["unit"]) == (q["symbol"], q["doc"], q["unit"])
            if p["range"]:
                assert p["range"]["text"] == q["range"]
            assert (p["applies_when"] is None) == (q["applies_when"] == "")


def test_every_parameter_is_a_keyword_with_its_default(noisy):
    V, F = noisy
    for m in md.methods():
        for p in m["parameters"]:
            assert p["name"] == p["option"][2:].replace("-", "_")
            assert set(p["preset_defaults"]) == {q["name"] for q in m["presets"]}
        defaults = md.presets(m["name"])
        first = next(iter(defaults.values())) if defaults else None
        if first:
            assert first == {p["name"]: p["default"] for p in m["parameters"]}


def test_presets():
    assert list(md.presets("aso")) == ["cad", "smooth"]
    assert md.presets("tv") == {}
    assert md.presets("aso")["cad"]["alpha"] == 4.0
