"""Shared set-up of the Python module's tests (run by CTest as Python.Tests, which sets
PYTHONPATH to build/python, SHADELAB_EXE, SHADELAB_SOURCE_DIR and SHADELAB_TEST_OUTPUT_DIR).
Every GPU render validates: the module raises RuntimeError on any validation message."""
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("SHADELAB_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
EXE = os.environ.get("SHADELAB_EXE", str(SOURCE_DIR / "build" / "bin" / "shadelab"))
DEFAULT_SCENE = str(SOURCE_DIR / "data" / "scenes" / "default.json")
SMALL = (96, 40)  # default.json's 960x400 / 10: quick on lavapipe


def run_cli(*args):
    """The CLI's result: (exit status, stdout, stderr)."""
    p = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


def cli_error(*args):
    """The one-line message the CLI prints after 'shadelab: error: ' (and fails with)."""
    status, _, err = run_cli(*args)
    assert status == 1, err
    lines = [l for l in err.splitlines() if l.startswith("shadelab: error: ")]
    assert len(lines) == 1, err
    return lines[0][len("shadelab: error: "):]


def read_exr(path):
    """An EXR read by OpenImageIO's own Python bindings: a reader independent of the module."""
    import numpy as np
    import OpenImageIO as oiio
    inp = oiio.ImageInput.open(str(path))
    assert inp, oiio.geterror()
    pixels = inp.read_image(0, 0, 0, 4, oiio.FLOAT)
    inp.close()
    return np.asarray(pixels, dtype=np.float32)


@pytest.fixture
def out(tmp_path):
    return tmp_path
