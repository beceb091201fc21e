"""Fixtures of the graspsim Python suite: the source tree, the graspsim program and scenes.

ctest runs this suite with PYTHONPATH=<build>/python, GRASPSIM_BINARY and GRASPSIM_SOURCE_DIR set
(python/CMakeLists.txt); run by hand, the defaults are the checkout and its build/ folder.
"""

import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(
    os.environ.get("GRASPSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(
    os.environ.get("GRASPSIM_BINARY", SOURCE_DIR / "build" / "planner" / "graspsim"))
SCENES = SOURCE_DIR / "scenes"


def run_cli(*args, check=True):
    """Runs the graspsim program; returns the completed process (text output)."""
    result = subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"graspsim {' '.join(map(str, args))} failed "
                             f"({result.returncode}):\n{result.stderr}")
    return result


@pytest.fixture(scope="session")
def cylinder_path():
    return SCENES / "cylinder.yaml"


def pytest_collection_finish(session):
    # the suite must never pass by running nothing: the program it compares with must exist
    if not BINARY.is_file():
        raise pytest.UsageError(f"graspsim program not found at {BINARY} (set GRASPSIM_BINARY)")
