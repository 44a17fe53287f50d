"""Fixtures of the pyshimmy tests: the shimmy CLI installed beside the package (the results
must equal its to the last digit) and the repository's examples."""
import os
import shutil
import subprocess

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture(scope="session")
def cli():
    """Run the shimmy CLI; returns (exit status, stdout, stderr)."""
    path = os.environ.get("SHIMMY_CLI") or shutil.which("shimmy")
    if not path:
        pytest.fail("the shimmy CLI is not on PATH (scripts/python.sh --test puts the venv's)")

    def run(*args, stdin=None):
        p = subprocess.run([path, *map(str, args)], input=stdin, capture_output=True, text=True)
        return p.returncode, p.stdout, p.stderr
    return run


@pytest.fixture(scope="session")
def examples():
    return os.path.join(REPO, "examples")


def read_csv_floats(path):
    """A CSV of numbers: header, rows of floats (the CLI writes each to read back exactly)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [[float(x) for x in line.split(",")] for line in f if line.strip()]
    return header, rows
