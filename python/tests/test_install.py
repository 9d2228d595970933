"""`cmake --install` puts a package that python3 imports from the dist-packages folder, and that
finds its own SPIR-V there (not the build tree's)."""
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import DEFAULT_SCENE


@pytest.mark.skipif("SHADELAB_BUILD_DIR" not in os.environ, reason="run by CTest")
def test_the_installed_package_imports_and_renders(tmp_path):
    cmake = os.environ.get("SHADELAB_CMAKE", "cmake")
    subprocess.run([cmake, "--install", os.environ["SHADELAB_BUILD_DIR"], "--prefix", tmp_path,
                    "--component", "python"], check=True, capture_output=True)
    packages = list(tmp_path.glob("lib/python3*/dist-packages/shadelab"))
    assert len(packages) == 1, list(tmp_path.rglob("*"))
    assert (packages[0] / "shaders" / "phong.frag.spv").is_file()
    assert not list((packages[0] / "shaders").glob("*.controls.spv"))  # the tests' variants
    env = {k: v for k, v in os.environ.items() if k != "SHADELAB_SHADER_DIR"}
    env["PYTHONPATH"] = str(packages[0].parent)
    code = ("import shadelab, sys; print(shadelab.__file__); "
            f"print(shadelab.render({DEFAULT_SCENE!r}, size=(8, 4), validation=True).shape)")
    p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                       cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    where, shape = p.stdout.split()[0], p.stdout.strip().splitlines()[1]
    assert pathlib.Path(where).is_relative_to(tmp_path) and shape == "(4, 8, 4)"
