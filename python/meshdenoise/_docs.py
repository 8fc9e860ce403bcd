"""Docstrings from the library's parameter tables (the same tables as the CLI's --help, the
README and docs/methods/*.md): used for the functions' __doc__ at import time and for the type
stub (meshdenoise._stubgen), so that no parameter is described a second time in Python."""
from __future__ import annotations

from . import _meshdenoise as _core

METHODS = _core.methods()  # list of dicts, in the library's order
VERTEX_PARAMETERS = _core.vertex_update_parameters()


def _number(value):
    if isinstance(value, bool):
        return "True" if value else "False"
    if isinstance(value, float):
        text = repr(value)
        return text[:-2] if text.endswith(".0") else text
    if isinstance(value, str):
        return repr(value)
    return repr(value)


def python_type(p, stub=False):
    """The Python type of parameter dict `p`: float, int, bool or (stub) a Literal of choices."""
    kind = p["kind"]
    if kind == "real":
        return "float"
    if kind == "integer":
        return "int"
    if kind == "flag":
        return "bool"
    if stub:
        return "Literal[" + ", ".join(repr(c) for c in p["choices"]) + "]"
    return "str"


def default_text(p):
    """'4 (cad), 8 (smooth)' when presets differ, else '4'."""
    per = p["preset_defaults"]
    values = list(per.values())
    if per and any(v != values[0] for v in values):
        return ", ".join(f"{_number(v)} ({name})" for name, v in per.items())
    return _number(p["default"])


def parameter_doc(p, indent="    "):
    """numpydoc entry of one parameter."""
    head = f"{p['keyword']} : {python_type(p)}, default {default_text(p)}"
    if p["range"] is not None:
        head += f", range {p['range']['text']}"
    elif p["kind"] == "choice":
        head += ", one of " + ", ".join(repr(c) for c in p["choices"])
    text = p["doc"]
    if p["symbol"]:
        text = f"({p['symbol']}) " + text
    if p["unit"]:
        text += f"; unit: {p['unit']}"
    if p["applies_when"]:
        text += f"; only with {p['applies_when']}"
    return f"{indent}{head}\n{indent}    {text}."


def method_section(m, indent="    "):
    lines = [f"{indent}method={m['name']!r}: {m['title']}"]
    if m["presets"]:
        lines.append(f"{indent}  presets: " + "; ".join(
            f"{p['name']!r} ({p['doc']})" if p["doc"] else repr(p["name"]) for p in m["presets"]))
    for p in m["parameters"]:
        lines.append(parameter_doc(p, indent + "  "))
    return "\n".join(lines)


DENOISE_HEAD = """Denoise the mesh (V, F) with `method`; returns a Result.

V is a float64 (n, 3) array, F an int32 or int64 (m, 3) array (C or F order). `preset` picks a
named starting point of the method: "auto" (the default, every method) chooses the parameters
from the mesh's estimated noise level and feature score (docs/methods/auto.md), as `meshdenoise
denoise`; None gives the method's defaults (the first preset). `method` None (the default) is
"aso", except that under preset "auto" with no parameter keyword auto may end with another of
the methods where it wins on the mesh (RHM on flat-faced parts at moderate and high noise,
bnf-global on smooth shapes at low noise; Result.method says which), as `meshdenoise denoise`
without --method. Under "auto", components more than 4x apart in mean edge length are denoised
as parts of one scale each, each with its own choice (Result.auto["parts"]). Every other keyword
is a parameter of the method (the CLI's --name with '_' for '-'), None meaning "keep the preset's
value". Unknown keywords raise TypeError, out-of-range values InvalidParameterError (a
ValueError) with the library's message. `progress(stage, iteration, max_iterations, residual)`
is called after every iteration with the GIL held; if it raises, the computation stops and the
exception propagates. The GIL is released while the library computes.

Result: V (n, 3), normals ((m, 3) filtered face normals, None for l0 and rhm), iterations,
residual, seconds, seconds_normals, seconds_vertices, reoriented_faces,
non_orientable_components, boundary_edges, nonmanifold_edges, components, degenerate_faces,
unreferenced_vertices, far_vertices, held_out_faces (what the input held, as `meshdenoise denoise --json` reports it), method, preset, parameters (every parameter's value, None where it
does not apply: the `parameters` object of `meshdenoise denoise --json`), alpha_bbox,
unfold_input and unfold_output (the fold repair's {folded_faces, folded_faces_left,
moved_vertices, rounds} where parameter unfold ran it, else None), auto ({noise_level,
feature_score, reason} with preset "auto", and "parts" where the mesh was denoised in parts,
else None), stage_seconds and stage_counts (each
stage's wall seconds and counts, as `meshdenoise denoise --json` has them).
"""

FILTER_HEAD = """Filter the face normals of (V, F) with a normal-filtering method (no vertex update).

Same arguments as denoise() for the methods below; returns a NormalsResult (normals, iterations,
residual, change, seconds, reoriented_faces, non_orientable_components, method, parameters).
The normals are in F's winding. update_vertices(V, F, result.normals, ...) with the method's
vertex_* parameters then gives denoise()'s V bitwise.
"""

UPDATE_HEAD = """Move the vertices of (V, F) so that the face normals approach `normals` ((m, 3), unit).

The vertex stage of the normal-filtering methods, with the same keywords as their vertex_*
parameters; returns a VerticesResult (V, iterations, residual, seconds, reoriented_faces,
parameters).
"""


def normal_filter_methods():
    return [m for m in METHODS if m["normal_filter"]]


def denoise_doc():
    body = "\n\n".join(method_section(m) for m in METHODS)
    return DENOISE_HEAD + "\nMethods and their keywords (from the library's parameter tables):\n\n" + body + "\n"


def filter_normals_doc():
    body = "\n\n".join(method_section(m) for m in normal_filter_methods())
    return FILTER_HEAD + "\nMethods and their keywords:\n\n" + body + "\n"


def update_vertices_doc():
    body = "\n".join(parameter_doc(p) for p in VERTEX_PARAMETERS)
    return UPDATE_HEAD + "\nKeywords:\n\n" + body + "\n"
