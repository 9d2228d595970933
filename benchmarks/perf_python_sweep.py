#!/usr/bin/env python3
"""A 100-frame sweep through shadelab.Renderer against `shadelab render --frames 100` on the same
scene: each as a fresh process, timed from start to exit (start-up, device, first frame, the
frames), and per frame (the CLI's median CPU time per frame against the median wall time of a
Renderer.render call, which also reads the scene with a moved light, checks whether it needs an
upload and hands back a numpy array). Prints numbers; asserts nothing (docs/python.md).

    PYTHONPATH=build/python python3 benchmarks/perf_python_sweep.py [--scene S] [--frames N]
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.dirname(HERE)


def sweep(scene, frames, size):
    """The Python side, run in its own process: prints its per-frame times."""
    import shadelab
    with shadelab.Renderer(scene, size=size) as r:
        r.render()  # the first frame, as the CLI's (pipelines compiled)
        calls, gpu = [], []
        for i in range(frames):
            x = -3 + 6 * i / max(1, frames - 1)
            r.render(overrides={"lights[2].position": [x, 2.5, 2.5]})
            calls.append(r.timings["call_ms"])
            gpu.append(r.timings["gpu_ms"])
        uploads = r.timings["scene_uploads"]
    print(f"python: {frames} frames: call median {statistics.median(calls):.3f} ms, gpu median "
          f"{statistics.median(gpu):.3f} ms, {uploads} upload(s)")


def timed(cmd, env=None):
    start = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    seconds = time.perf_counter() - start
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{p.stderr}")
    return seconds, p.stdout


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scene", default=os.path.join(SOURCE_DIR, "data/scenes/default.json"))
    p.add_argument("--frames", type=int, default=100)
    p.add_argument("--size", default="", help="WIDTHxHEIGHT (default: the scene's)")
    p.add_argument("--exe", default=os.path.join(SOURCE_DIR, "build/bin/shadelab"))
    p.add_argument("--runs", type=int, default=3, help="each side runs this many times: medians")
    p.add_argument("--python-side", action="store_true", help=argparse.SUPPRESS)
    a = p.parse_args()
    size = tuple(int(v) for v in a.size.lower().split("x")) if a.size else None
    if a.python_side:
        return sweep(a.scene, a.frames, size)

    cli_s, py_s, cli_frame, py_frame = [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        cli = [a.exe, "render", a.scene, "-o", os.path.join(tmp, "out.exr"), "--frames",
               str(a.frames)] + (["--size", a.size] if a.size else [])
        py = [sys.executable, os.path.abspath(__file__), "--python-side", "--scene", a.scene,
              "--frames", str(a.frames)] + (["--size", a.size] if a.size else [])
        for _ in range(a.runs):
            s, out = timed(cli)
            cli_s.append(s)
            cli_frame.append(float(re.search(r"cpu median ([0-9.]+) ms", out).group(1)))
            s, out = timed(py)
            py_s.append(s)
            py_frame.append(float(re.search(r"call median ([0-9.]+) ms", out).group(1)))
            print(out.strip())
    cs, ps = statistics.median(cli_s), statistics.median(py_s)
    cf, pf = statistics.median(cli_frame), statistics.median(py_frame)
    print(f"scene {a.scene}, {a.frames} frames, median of {a.runs} runs")
    print(f"whole process: shadelab render --frames {a.frames} {cs:.3f} s, Renderer sweep "
          f"{ps:.3f} s: ratio {ps / cs:.3f}")
    print(f"per frame: CLI cpu median {cf:.3f} ms, Renderer.render median {pf:.3f} ms: ratio "
          f"{pf / cf:.3f}")


if __name__ == "__main__":
    main()
