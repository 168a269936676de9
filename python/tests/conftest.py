"""pytest set-up of the Python API tests: the built module (MANTA_PYTHON_DIR, default
build/python) first on the path, and paths to the source tree and the CLI."""
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.environ.get("MANTA_PYTHON_DIR", os.path.join(ROOT, "build", "python")))


@pytest.fixture
def root():
    return ROOT


@pytest.fixture
def cli():
    """The manta command line of the same build."""
    return os.environ.get("MANTA_CLI", os.path.join(ROOT, "build", "app", "manta"))


@pytest.fixture
def suboff_set():
    import manta
    return manta.read_set(os.path.join(ROOT, "data", "vehicles", "suboff_roddy1990.json"))
