#!/usr/bin/env python3
"""Renders one scene with flat, Gouraud and Phong shading, compares each with the exact reference
and plots the error against the GPU time per frame (matplotlib, Agg: writes a PNG).

    PYTHONPATH=build/python python3 examples/compare_shading.py data/scenes/default.json \
        -o compare_shading.png --size 480x200 --frames 10
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import shadelab  # noqa: E402

METHODS = ["flat", "gouraud", "phong"]


def measure(scene, size, frames, spp):
    reference = shadelab.reference(scene, spp=spp, size=size)
    rows = []
    for method in METHODS:
        with shadelab.Renderer(scene, shading=method, size=size) as r:
            image = r.render()  # the first frame compiles the pipelines: not timed
            gpu = []
            for _ in range(frames):
                r.render()
                gpu.append(r.timings["gpu_ms"])
        # Shading error inside the silhouette: both images cover the pixel.
        metrics = shadelab.compare(image, reference, mask="both")
        rows.append((method, float(np.median(gpu)), metrics["rmse"], metrics["p99"]))
    return rows


def plot(rows, title, output):
    fig, ax = plt.subplots(figsize=(6, 4))
    for method, gpu_ms, rmse, p99 in rows:
        ax.scatter(gpu_ms, rmse, s=60)
        ax.annotate(f"{method} (p99 {p99:.3g})", (gpu_ms, rmse), textcoords="offset points",
                    xytext=(6, 6))
    ax.set_xlabel("GPU time per frame (ms, median)")
    ax.set_ylabel("RMSE against the exact reference (covered pixels)")
    ax.set_yscale("log")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(output, dpi=120)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scene", help="scene file (the exact reference draws analytic shapes)")
    p.add_argument("-o", "--output", default="compare_shading.png", help="the plot (PNG)")
    p.add_argument("--size", default="480x200", help="WIDTHxHEIGHT")
    p.add_argument("--frames", type=int, default=10, help="timed frames per method")
    p.add_argument("--spp", type=int, default=16, help="reference samples per pixel (a square)")
    a = p.parse_args()
    size = tuple(int(v) for v in a.size.lower().split("x"))
    rows = measure(a.scene, size, a.frames, a.spp)
    for method, gpu_ms, rmse, p99 in rows:
        print(f"{method:8s} gpu {gpu_ms:8.3f} ms  rmse {rmse:.6g}  p99 {p99:.6g}")
    plot(rows, a.scene, a.output)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
