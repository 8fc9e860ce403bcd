"""Shared fixtures. The package is imported from the build tree (${MESHDENOISE_BUILD_DIR:-build}/
python) when it exists there, else from wherever Python finds it (an installed copy); set
MESHDENOISE_TEST_INSTALLED=1 to test the installed one even when a build tree exists."""
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("MESHDENOISE_BUILD_DIR", REPO / "build"))
if not BUILD.is_absolute():
    BUILD = REPO / BUILD
if os.environ.get("MESHDENOISE_TEST_INSTALLED") != "1" and (BUILD / "python" / "meshdenoise").is_dir():
    sys.path.insert(0, str(BUILD / "python"))

import meshdenoise as md  # noqa: E402

DATA = pathlib.Path(os.environ.get("MESHDENOISE_DATA_DIR", REPO.parent / "shared" / "data"))
CLI = BUILD / "meshdenoise"


def run_cli(*args, check=True):
    """Runs build/meshdenoise; returns the CompletedProcess (text)."""
    if not CLI.exists():
        pytest.skip(f"no CLI at {CLI}")
    p = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True,
                       env={**os.environ, "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS", "1")})
    if check and p.returncode != 0:
        raise AssertionError(f"meshdenoise {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return p


@pytest.fixture(scope="session")
def noisy():
    """A small generated CAD-like part with seeded noise: (V, F), about 1k faces."""
    V, F = md.shape("cad_part", 8)
    return md.add_noise(V, F, level=0.3, seed=5), F


@pytest.fixture(scope="session")
def clean_and_noisy():
    V, F = md.shape("cad_part", 8)
    return (V, F), (md.add_noise(V, F, level=0.3, seed=5), F)


def pair(name):
    d = DATA / "pairs" / name
    if not (d / "noisy.obj").exists():
        pytest.skip(f"shared pair {d} is absent")
    return d
