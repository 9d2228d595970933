"""examples/compare_shading.py runs and plots; its errors order the methods as the lecture does
(per pixel is closer to the exact image than per vertex, per vertex closer than per triangle)."""
import re
import subprocess
import sys

from conftest import DEFAULT_SCENE, SOURCE_DIR


def test_compare_shading_plots_error_against_time(out):
    png = out / "plot.png"
    p = subprocess.run([sys.executable, SOURCE_DIR / "examples" / "compare_shading.py",
                        DEFAULT_SCENE, "-o", png, "--size", "192x80", "--frames", "2",
                        "--spp", "4"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rmse = dict(re.findall(r"^(\w+) .* rmse ([0-9.e-]+)", p.stdout, re.M))
    assert float(rmse["phong"]) < float(rmse["gouraud"]) < float(rmse["flat"]), p.stdout
