"""Fixtures of the vsrrt Python tests: the vsrrt program (the tests compare with its outputs) and the
recorded data in ../shared/data (tests that need it skip when it is absent)."""
import json
import os
import pathlib
import subprocess

import pytest

import vsrrt


@pytest.fixture(scope="session")
def program():
    """Path of the vsrrt program (ctest sets VSRRT_PROGRAM)."""
    path = os.environ.get("VSRRT_PROGRAM", "")
    if not path or not os.path.exists(path):
        pytest.skip("VSRRT_PROGRAM is not set to the vsrrt program")
    return path


@pytest.fixture(scope="session")
def shared_data():
    """The recorded third-party data folder."""
    path = pathlib.Path(os.environ.get("VSRRT_SHARED_DATA_DIR", pathlib.Path(vsrrt.data_dir) / ".." / "shared" / "data"))
    if not path.is_dir():
        pytest.skip(f"recorded data not found at {path}")
    return path


@pytest.fixture
def run_cli(program, tmp_path):
    """Runs `vsrrt ARGS --out DIR` in a fresh folder and returns the folder (exit code checked)."""

    def run(*args, expect=0):
        out = tmp_path / f"cli_{len(list(tmp_path.iterdir()))}"
        done = subprocess.run([program, *map(str, args), "--out", str(out)], capture_output=True, text=True)
        assert done.returncode == expect, done.stderr
        return out

    return run


def read_json(path):
    with open(path) as f:
        return json.load(f)
