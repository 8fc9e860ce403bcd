"""The GIL is released while the library computes; progress callables and cancellation."""
import threading
import time

import numpy as np
import pytest

from conftest import md


@pytest.fixture(scope="module")
def larger():
    V, F = md.shape("cad_part", 40)
    return md.add_noise(V, F, level=0.3, seed=2), F


def test_another_python_thread_runs_while_denoise_is_in_flight(larger):
    V, F = larger
    done = threading.Event()
    box = {}

    def work():
        t0 = time.perf_counter()
        box["result"] = md.denoise(V, F, iterations=40, tolerance=0.0)
        box["seconds"] = time.perf_counter() - t0
        done.set()

    worker = threading.Thread(target=work)
    ticks, gaps = 0, []
    worker.start()
    last = time.perf_counter()
    while not done.is_set():
        ticks += 1
        now = time.perf_counter()
        gaps.append(now - last)
        last = now
    worker.join()
    seconds = box["seconds"]
    assert seconds > 0.2, "the mesh is too small to tell"
    # With the GIL held for the whole call, this loop would stall for about `seconds`.
    assert ticks > 1000
    assert max(gaps) < 0.5 * seconds, (max(gaps), seconds)


def test_two_threads_give_the_serial_results(noisy):
    V, F = noisy
    serial = [md.denoise(V, F, method=m).V for m in ("aso", "bnf-local")]
    out = [None, None]

    def run(i, m):
        out[i] = md.denoise(V, F, method=m).V

    threads = [threading.Thread(target=run, args=(i, m)) for i, m in enumerate(("aso", "bnf-local"))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(np.array_equal(a, b) for a, b in zip(out, serial))


def test_progress_receives_every_iteration_of_every_stage(noisy):
    V, F = noisy
    calls = []
    r = md.denoise(V, F, iterations=6, tolerance=0.0, vertex_iterations=4,
                   progress=lambda *a: calls.append(a))
    normals = [c for c in calls if c[0] == "normals"]
    vertices = [c for c in calls if c[0] == "vertices"]
    assert [c[1] for c in normals] == [1, 2, 3, 4, 5, 6] and all(c[2] == 6 for c in normals)
    assert [c[1] for c in vertices] == [1, 2, 3, 4] and all(c[2] == 4 for c in vertices)
    assert all(isinstance(c[3], float) for c in calls)
    assert r.iterations == 6
    assert calls == sorted(calls, key=lambda c: c[0] != "normals")  # normals first
    # L0 reports "positions"
    stages = set()
    md.denoise(V, F, method="l0", progress=lambda s, *a: stages.add(s))
    assert stages == {"positions"}


class Stop(Exception):
    pass


@pytest.mark.parametrize("method", [m["name"] for m in md.methods()])
def test_raising_in_progress_cancels_and_reraises(noisy, method):
    V, F = noisy
    calls = []

    def progress(stage, it, n, res):
        calls.append(stage)
        if len(calls) == 2:
            raise Stop(f"stop at {stage} {it}")

    with pytest.raises(Stop, match="stop at") as e:
        md.denoise(V, F, method=method, progress=progress)
    assert len(calls) == 2  # nothing ran after the raise
    assert e.traceback[-1].name == "progress"  # the original traceback survives
    # and the next call is unaffected
    assert np.array_equal(md.denoise(V, F, method=method).V, md.denoise(V, F, method=method).V)


def test_cancel_in_vertex_stage_and_other_functions(noisy):
    V, F = noisy

    def stop_in_vertices(stage, *a):
        if stage == "vertices":
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        md.denoise(V, F, method="aso", progress=stop_in_vertices)  # a vertex stage: ASO
    with pytest.raises(Stop):
        md.filter_normals(V, F, progress=lambda *a: (_ for _ in ()).throw(Stop()))
    n = md.filter_normals(V, F).normals
    with pytest.raises(Stop):
        md.update_vertices(V, F, n, progress=lambda *a: (_ for _ in ()).throw(Stop()))


def test_progress_must_be_callable(noisy):
    V, F = noisy
    with pytest.raises(TypeError, match="progress must be callable"):
        md.denoise(V, F, progress=3)
