# Shared by the Python tests (ctest runs them with PYTHONPATH=build/<preset>/python, KBC_CLI=the kbc
# program, KBC_SOURCE_DIR=the source tree, KBC_PYTHON_LOOP=the C++ reference loop).
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("KBC_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def cli(*args):
    """Runs the kbc program; its stdout."""
    program = os.environ.get("KBC_CLI")
    if not program:
        pytest.skip("KBC_CLI (the kbc program) not given")
    done = subprocess.run([program, *map(str, args)], capture_output=True, text=True, check=True)
    return done.stdout


def cli_json(*args):
    return json.loads(cli(*args, "--format", "json"))


@pytest.fixture
def source_dir():
    return SOURCE_DIR


@pytest.fixture
def scenario(source_dir):
    return lambda name: str(source_dir / "scenarios" / name)
