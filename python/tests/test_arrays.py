"""numpy in, numpy out: accepted layouts and dtypes, TypeErrors for the rest, and what is copied.

What is true (module.cpp, docs/python.md): the library's functions take read-only views
(VerticesRef / FacesRef in include/meshdenoise/mesh.h) with free strides, so a float64 V and an
int32 F are read where they lie in C order, F order and positively strided views; reversed or
broadcast strides, misaligned buffers and int64 F (the library's indices are int) are copied once.
Results are handed to numpy without a copy: the arrays wrap the library's result matrices and own
them (through a capsule), so they are F-ordered and writeable."""
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from conftest import md


def test_layouts_and_index_dtypes_give_identical_results(noisy):
    V, F = noisy
    ref = md.denoise(V, F, iterations=5).V
    variants = [
        (np.ascontiguousarray(V), np.ascontiguousarray(F, dtype=np.int32)),
        (np.asfortranarray(V), np.asfortranarray(F, dtype=np.int64)),
        (np.ascontiguousarray(V), F.astype(np.int64)),
        (np.repeat(V, 2, axis=1)[:, ::2], np.repeat(F, 2, axis=0)[::2]),  # strided views
    ]
    for Vx, Fx in variants:
        assert np.array_equal(md.denoise(Vx, Fx, iterations=5).V, ref)
    wide = np.zeros((len(V), 6))
    wide[:, ::2] = V
    view = wide[:, ::2]
    assert not view.flags.c_contiguous and not view.flags.f_contiguous
    assert np.array_equal(md.denoise(view, F, iterations=5).V, ref)


@pytest.mark.parametrize("method", [m["name"] for m in md.methods()])
def test_every_method_gives_the_same_bits_for_every_layout(noisy, method):
    # The library reads the numpy buffer in place with its strides; no result may depend on them
    # (a reduction over a strided column rounds differently from one over a contiguous column).
    V, F = noisy
    wide = np.zeros((len(V), 6))
    wide[:, 1::2] = V
    results = [md.denoise(Vx, Fx, method=method).V for Vx, Fx in [
        (np.asfortranarray(V), np.asfortranarray(F, dtype=np.int32)),
        (np.ascontiguousarray(V), np.ascontiguousarray(F, dtype=np.int32)),
        (wide[:, 1::2], F.astype(np.int64)), (V[::-1][::-1], F)]]
    assert all(np.array_equal(r, results[0]) for r in results[1:])


def test_outputs_are_owned_by_python_without_a_copy(noisy):
    V, F = noisy
    r = md.denoise(V, F, iterations=3)
    for a in (r.V, r.normals):
        assert a.dtype == np.float64 and a.shape[1] == 3
        # no copy: the array wraps the library's result matrix (column-major) and owns it
        assert a.flags.f_contiguous and not a.flags.owndata
        assert type(a.base).__name__ == "PyCapsule"
        assert a.flags.writeable
        assert not np.shares_memory(a, V)
    a = r.V
    del r
    a += 0.0  # still valid after the Result is gone: the capsule keeps the matrix alive


def copies(call):
    """How many V/F arguments `call` made the extension copy instead of view in place."""
    before = md._meshdenoise._input_copies()
    call()
    return md._meshdenoise._input_copies() - before


def test_contiguous_and_strided_inputs_are_viewed_not_copied(noisy):
    V, F = noisy
    F32 = F.astype(np.int32)
    wide = np.zeros((len(V), 6))
    wide[:, ::2] = V
    layouts_V = [np.ascontiguousarray(V), np.asfortranarray(V), wide[:, ::2]]
    layouts_F = [np.ascontiguousarray(F32), np.asfortranarray(F32)]
    for Vx in layouts_V:
        for Fx in layouts_F:
            assert copies(lambda: md.denoise(Vx, Fx, iterations=2)) == 0
            assert copies(lambda: md.filter_normals(Vx, Fx, iterations=2)) == 0
            assert copies(lambda: md.msae(Vx, Fx, Vx)) == 0
            assert copies(lambda: md.ev2(Vx, Fx, Vx, Fx)) == 0
            assert copies(lambda: md.evaluate(Vx, Fx, Vx, Fx)) == 0
            assert copies(lambda: md.info(Vx, Fx)) == 0
            assert copies(lambda: md.add_noise(Vx, Fx)) == 0
    # what cannot be viewed is copied, once per argument
    assert copies(lambda: md.msae(V[::-1], F32, V)) == 1            # reversed rows
    assert copies(lambda: md.msae(V, F32[:, ::-1], V)) == 1         # reversed columns
    assert copies(lambda: md.msae(V, F.astype(np.int64), V)) == 1   # int64 indices: narrowed
    # once for the whole of md.denoise under auto (its estimate, parts check and run)
    assert copies(lambda: md.denoise(V, F.astype(np.int64), iterations=2)) == 1
    raw = np.zeros(V.size * 8 + 1, dtype=np.uint8)
    misaligned = np.frombuffer(raw.data, dtype=np.float64, count=V.size, offset=1).reshape(V.shape)
    misaligned[:] = V
    assert copies(lambda: md.msae(misaligned, F32, V)) == 1
    # and every path gives the same numbers
    assert md.msae(V[::-1][::-1], F32, misaligned) == 0.0


def test_a_huge_input_does_not_raise_peak_memory_by_its_size(tmp_path):
    """Measured, not introspected: in a fresh interpreter, the peak RSS that md.msae adds on a
    192 MB V (two arguments: 384 MB if they were copied), with one triangle. The same call on a
    reversed view of V, which must be copied, shows that the measurement sees copies."""
    script = textwrap.dedent("""
        import resource, sys
        import numpy as np
        import meshdenoise as md
        def peak_mib():
            return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        n = 8_000_000
        V = np.random.default_rng(1).random((n, 3))     # 183 MiB, C order
        if sys.argv[1] == "fortran":
            V = np.asfortranarray(V)
        elif sys.argv[1] == "reversed":
            V = V[::-1]
        F = np.array([[0, 1, 2]], dtype=np.int32)
        before = peak_mib()
        md.msae(V, F, V)
        print(peak_mib() - before, V.nbytes / 2**20)
    """)
    env = {**os.environ, "PYTHONPATH": os.path.dirname(os.path.dirname(md.__file__))}
    grown = {}
    for layout in ("c", "fortran", "reversed"):
        p = subprocess.run([sys.executable, "-c", script, layout], capture_output=True, text=True,
                           env=env, timeout=120)
        assert p.returncode == 0, p.stderr
        grown[layout], size = map(float, p.stdout.split())
    assert grown["c"] < 0.1 * size and grown["fortran"] < 0.1 * size, (grown, size)
    assert grown["reversed"] > 1.5 * size, (grown, size)  # two copies, one per argument


def test_inputs_are_never_modified(noisy):
    V, F = noisy
    V0, F0 = V.copy(), F.copy()
    md.denoise(V, F, iterations=5)
    md.update_vertices(V, F, md.filter_normals(V, F, iterations=2).normals)
    assert np.array_equal(V, V0) and np.array_equal(F, F0)


@pytest.mark.parametrize("bad, words", [
    (lambda V: V.astype(np.float32), "float32"),
    (lambda V: V[:, :2], "(n, 3)"),
    (lambda V: V.ravel(), "shape"),
    (lambda V: V.tolist(), "list"),
    (lambda V: V.astype(np.int64), "int64"),
])
def test_bad_vertices_are_a_type_error_saying_what_was_expected(noisy, bad, words):
    V, F = noisy
    with pytest.raises(TypeError) as e:
        md.denoise(bad(V), F)
    assert "V must be a numpy float64 array of shape (n, 3)" in str(e.value)
    assert words in str(e.value)


@pytest.mark.parametrize("bad", [
    lambda F: F.astype(np.float64), lambda F: F.astype(np.uint32), lambda F: F[:, :2],
    lambda F: F.astype(np.int16), lambda F: F.tolist(),
])
def test_bad_faces_are_a_type_error(noisy, bad):
    V, F = noisy
    with pytest.raises(TypeError, match=r"F must be a numpy int32 or int64 array of shape \(m, 3\)"):
        md.denoise(V, bad(F))


def test_int64_indices_beyond_32_bits_are_an_invalid_mesh(noisy):
    V, F = noisy
    F = F.astype(np.int64)
    F[0, 0] = 2**40
    with pytest.raises(md.InvalidMeshError, match="does not fit a 32-bit vertex index"):
        md.denoise(V, F)


def test_every_function_checks_its_arrays(noisy):
    V, F = noisy
    bad = V.astype(np.float32)
    for call in (lambda: md.add_noise(bad, F), lambda: md.msae(bad, F, V), lambda: md.msae(V, F, bad),
                 lambda: md.ev2(V, F, bad, F), lambda: md.info(bad, F), lambda: md.evaluate(V, F, bad, F),
                 lambda: md.update_vertices(V, F, bad[: len(F)]),
                 lambda: md.filter_normals(bad, F)):
        with pytest.raises(TypeError):
            call()


def test_coordinates_too_large_raise_instead_of_crashing():
    # 1e300 is finite, but its areas overflow: every entry point says so (it was a segfault).
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]]) * 1e300
    F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], np.int32)
    for call in (lambda: md.info(V, F), lambda: md.denoise(V, F), lambda: md.denoise(V, F, preset="cad")):
        with pytest.raises(md.InvalidMeshError, match="beyond 1e\\+30"):
            call()
