"""md.batch: serial, threads, a Dask LocalCluster of two worker processes (bitwise the serial
outputs), per-file failures, resume."""
import json
import os
import pathlib

import pytest

from conftest import md


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("in")
    for i, (shape, n) in enumerate([("cad_part", 6), ("cube", 5), ("icosphere", 2), ("cad_part", 7)]):
        V, F = md.shape(shape, n)
        md.write(d / f"m{i}.{['obj', 'ply', 'off', 'obj'][i]}", md.add_noise(V, F, level=0.3, seed=i + 1), F)
    (d / "broken.obj").write_text("v 0 0 0\nf 1 2 3\n")
    (d / "notes.txt").write_text("not a mesh")
    return d


def outputs(d):
    return {p.name: p.read_bytes() for p in sorted(pathlib.Path(d).iterdir())
            if p.suffix in (".obj", ".ply", ".off")}


def test_serial_failures_and_resume(tmp_path, inputs):
    lines = []
    s = md.batch(inputs, tmp_path / "out", iterations=10, status=lines.append)
    assert (s["done"], s["skipped"], s["failed"]) == (4, 0, 1)
    failed = [f for f in s["files"] if f["status"] == "failed"]
    assert failed[0]["input"].endswith("broken.obj") and "IoError" in failed[0]["error"]
    assert len(lines) == 5 and any(line.startswith("FAILED") for line in lines)
    assert json.loads((tmp_path / "out" / "batch-summary.json").read_text())["done"] == 4
    # each output is what md.denoise gives
    m = md.read(inputs / "m0.obj")
    # md.batch uses the method's defaults (preset=None), not auto
    assert (md.read(tmp_path / "out" / "m0.obj").V ==
            md.denoise(m.V, m.F, preset=None, iterations=10).V).all()
    mtimes = {p: os.stat(p).st_mtime_ns for p in (tmp_path / "out").glob("m*")}
    again = md.batch(inputs, tmp_path / "out", iterations=10)
    assert (again["done"], again["skipped"], again["failed"]) == (0, 4, 1)
    assert mtimes == {p: os.stat(p).st_mtime_ns for p in (tmp_path / "out").glob("m*")}
    changed = md.batch(inputs, tmp_path / "out", iterations=11)  # other parameters: redone
    assert changed["done"] == 4


def test_parameters_are_checked_before_any_file(tmp_path, inputs):
    with pytest.raises(md.InvalidParameterError):
        md.batch(inputs, tmp_path / "out", alpha=-1.0)
    with pytest.raises(TypeError):
        md.batch(inputs, tmp_path / "out", sigma_s=1.0)
    assert not (tmp_path / "out").exists()


def test_threads_and_list_input(tmp_path, inputs):
    serial = md.batch(inputs, tmp_path / "serial", method="bnf-local")
    listing = tmp_path / "list.txt"
    listing.write_text("\n".join(str(p) for p in sorted(inputs.glob("m*"))) + "\n")
    threaded = md.batch(listing, tmp_path / "threads", method="bnf-local", jobs=2, extension=".ply")
    assert threaded["done"] == 4 and serial["done"] == 4
    for name in outputs(tmp_path / "serial"):
        a = md.read(tmp_path / "serial" / name)
        b = md.read(tmp_path / "threads" / (pathlib.Path(name).stem + ".ply"))
        assert (a.V == b.V).all()


def test_dask_local_cluster_equals_serial(tmp_path, inputs, monkeypatch):
    distributed = pytest.importorskip("distributed", reason="python3-distributed is not installed")
    # worker processes import meshdenoise from where this process does
    monkeypatch.setenv("PYTHONPATH", str(pathlib.Path(md.__file__).parents[1]))
    monkeypatch.setenv("OMP_NUM_THREADS", "1")
    serial = md.batch(inputs, tmp_path / "serial", iterations=15)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:
        dask = md.batch(inputs, tmp_path / "dask", iterations=15, client=client)
        workers = len(client.scheduler_info()["workers"])
    assert workers == 2
    assert (dask["done"], dask["failed"]) == (serial["done"], serial["failed"]) == (4, 1)
    assert outputs(tmp_path / "dask") == outputs(tmp_path / "serial")  # bitwise


def test_interrupt_on_threads_cancels_the_files_not_started(tmp_path):
    # Ctrl-C (here: raised from the status callback, in the calling thread as a signal would be)
    # during a threaded batch: the files not started are cancelled, those running finish, and the
    # summary of what was done is written before KeyboardInterrupt propagates.
    d = tmp_path / "in"
    d.mkdir()
    V, F = md.shape("icosphere", 4)
    for i in range(8):
        md.write(d / f"m{i}.ply", md.add_noise(V, F, level=0.3, seed=i + 1), F, binary=True)
    raised = []

    def status(line):
        if not raised:
            raised.append(line)
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        md.batch(d, tmp_path / "out", jobs=2, status=status)
    s = json.loads((tmp_path / "out" / "batch-summary.json").read_text())
    assert s["interrupted"] is True
    assert 1 <= s["done"] < 8, s["done"]
    written = {p.name for p in (tmp_path / "out").glob("*.ply")}
    assert written == {os.path.basename(f["output"]) for f in s["files"]}
