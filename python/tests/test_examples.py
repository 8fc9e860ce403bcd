"""The examples of docs/python.md run (python/examples/)."""
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import REPO, md, pair

EXAMPLES = REPO / "python" / "examples"


def run(script, *args, cwd):
    env = {**os.environ, "PYTHONPATH": str(pathlib.Path(md.__file__).parents[1]), "MPLBACKEND": "Agg"}
    p = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)], cwd=cwd, env=env,
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_error_histogram_generated(tmp_path):
    pytest.importorskip("matplotlib", reason="python3-matplotlib is not installed")
    out = run("error_histogram.py", "-o", tmp_path / "h.png", cwd=tmp_path)
    assert "MSAE" in out and (tmp_path / "h.png").stat().st_size > 1000


def test_error_histogram_on_the_shared_pair(tmp_path):
    pytest.importorskip("matplotlib", reason="python3-matplotlib is not installed")
    d = pair("fandisk-0.3")
    run("error_histogram.py", d / "noisy.obj", d / "clean.obj", "-o", tmp_path / "h.png", cwd=tmp_path)
    assert (tmp_path / "h.png").exists()


def test_denoise_open3d(tmp_path):
    pytest.importorskip("open3d", reason="python3-open3d is not installed")
    out = run("denoise_open3d.py", tmp_path / "d.ply", cwd=tmp_path)
    assert "MSAE" in out and (tmp_path / "d.ply").exists()
    m = md.read(tmp_path / "d.ply")
    assert m.F.shape[1] == 3
