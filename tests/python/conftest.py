"""Fixtures of the Python module's tests (run by ctest: tests/CMakeLists.txt sets
PYTHONPATH to the build tree's python/ and FORMICA_BIN to the formica it built)."""
import os
import subprocess

import pytest

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def world(name):
    return os.path.join(SOURCE, "worlds", name)


@pytest.fixture
def cli():
    """Runs the formica command line; returns (exit code, stdout, stderr)."""
    binary = os.environ.get("FORMICA_BIN", os.path.join(SOURCE, "build", "bin", "formica"))

    def run(*args):
        p = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        return p.returncode, p.stdout, p.stderr

    return run
