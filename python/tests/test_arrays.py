"""numpy in, numpy out: accepted layouts and dtypes, TypeErrors for the rest, and what is copied.

What is true (module.cpp's header): the library's functions take its own column-major owning
Vertices/Faces, so V and F are copied exactly once into them (a memcpy for F-ordered float64 V);
results are handed to numpy without a copy: the arrays wrap the library's result matrices and
own them (through a capsule), so they are F-ordered and writeable."""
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


def test_input_is_copied_once_and_never_modified(noisy):
    V, F = noisy
    V0, F0 = V.copy(), F.copy()
    seen = []

    def progress(stage, it, n, res):
        # The library works on its own copy of V: changing the caller's array mid-run changes
        # nothing (and this is the only way to observe the copy from Python).
        if not seen:
            V_live[:] = 0.0
        seen.append(stage)

    V_live = V.copy()
    r1 = md.denoise(V_live, F, iterations=5, progress=progress)
    r2 = md.denoise(V, F, iterations=5)
    assert np.array_equal(r1.V, r2.V)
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
