"""Shared set-up of the Python tests: they run under ctest with Debian's interpreter and
PYTHONPATH=<build>/python (tests/CMakeLists.txt), from the source tree; the built
command-line program is <build>/bin/pneumarm, the temporary folders are under the build
tree's test_tmp (TEST_TMPDIR)."""

import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("PNEUMARM_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BINARY_DIR = pathlib.Path(os.environ.get("PNEUMARM_BINARY_DIR", SOURCE_DIR / "build"))
EXPERIMENTS = SOURCE_DIR / "config" / "experiments"
CLI = BINARY_DIR / "bin" / "pneumarm"
# the example controller plugin (docs/examples/plugin), built in the tree
EXAMPLE_PLUGIN = pathlib.Path(os.environ.get(
    "PNEUMARM_EXAMPLE_PLUGIN", BINARY_DIR / "tests" / "libpneumarm_example_plugin.so"))


@pytest.fixture
def tmp(tmp_path_factory, request):
    """A fresh folder for one test, under TEST_TMPDIR when ctest sets it."""
    base = os.environ.get("TEST_TMPDIR")
    if base:
        folder = pathlib.Path(base) / ("python_" + request.node.name)
        if folder.exists():
            import shutil
            shutil.rmtree(folder)
        folder.mkdir(parents=True)
        return folder
    return tmp_path_factory.mktemp(request.node.name)
