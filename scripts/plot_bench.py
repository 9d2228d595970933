#!/usr/bin/env python3
"""Plots for `shadelab bench` (called by it; also runnable by hand): plot_bench.py OUT_DIR.

Reads OUT_DIR/results.json and writes, into OUT_DIR:
  error_vs_time.png        shading RMSE against GPU time per pipeline, one curve over tessellation,
                           Pareto front (no other configuration is both faster and more accurate)
  silhouette_vs_tessellation.png  coverage-error pixels against triangle count
  time_vs_resolution.png   GPU time against pixel count
  time_vs_lights.png       GPU time against the number of point lights
  images.png               the base configuration's images and error heat-maps side by side
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

METHODS = ["flat", "gouraud", "phong"]
COLOURS = {"flat": "tab:blue", "gouraud": "tab:orange", "phong": "tab:green"}


def rows_of(rows, scene, sweep):
    return [r for r in rows if r["scene"] == scene and r["sweep"] == sweep]


def pareto(points):
    """Points (time, error, label) not dominated by another that is faster and at least as accurate."""
    front, best = [], float("inf")
    for p in sorted(points):
        if p[1] < best:
            front.append(p)
            best = p[1]
    return front


def reference_of(rows):
    """The reference the rows were measured against ("exact" or "raster-phong"; one per scene)."""
    return rows[0].get("reference", "exact") if rows else "exact"


def figure_per_scene(scenes, title):
    fig, axes = plt.subplots(1, len(scenes), figsize=(6.4 * len(scenes), 4.8), squeeze=False)
    fig.suptitle(title)
    return fig, axes[0]


def plot_error_vs_time(rows, scenes, device, out):
    fig, axes = figure_per_scene(scenes, f"Shading error vs GPU time over tessellation ({device})")
    for ax, scene in zip(axes, scenes):
        sel = rows_of(rows, scene, "tessellation")
        points = []
        for m in METHODS:
            rs = sorted((r for r in sel if r["method"] == m), key=lambda r: r["triangles"])
            xs = [r["gpu_ms_median"] for r in rs]
            ys = [max(r["shading_rmse"], 1e-7) for r in rs]
            ax.plot(xs, ys, "o-", color=COLOURS[m], label=m)
            for r, x, y in zip(rs, xs, ys):
                ax.annotate(f'{r["segments"]}×{r["rings"]}', (x, y), fontsize=7, textcoords="offset points",
                            xytext=(3, 3))
                points.append((x, y, m))
        front = pareto(points)
        ax.plot([p[0] for p in front], [p[1] for p in front], "k--", lw=1, label="Pareto front")
        ax.scatter([p[0] for p in front], [p[1] for p in front], s=90, facecolors="none", edgecolors="k")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("GPU time per frame (ms, median)")
        ax.set_ylabel(f"shading RMSE vs {reference_of(sel)} reference")
        w, h = (sel[0]["width"], sel[0]["height"]) if sel else (0, 0)
        ax.set_title(f"{scene}: {w}×{h}, {sel[0]['lights'] if sel else 0} point lights")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "error_vs_time.png"), dpi=110)
    plt.close(fig)


def plot_silhouette(rows, scenes, device, out):
    fig, axes = figure_per_scene(scenes, f"Silhouette error vs tessellation ({device})")
    for ax, scene in zip(axes, scenes):
        sel = rows_of(rows, scene, "tessellation")
        for m in METHODS:
            rs = sorted((r for r in sel if r["method"] == m), key=lambda r: r["triangles"])
            ax.plot([r["triangles"] for r in rs], [max(r["silhouette_pixels"], 0.5) for r in rs], "o-",
                    color=COLOURS[m], label=m, alpha=0.7)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("triangles")
        ax.set_ylabel(f"pixels whose coverage differs from the {reference_of(sel)} reference")
        ax.set_title(scene)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "silhouette_vs_tessellation.png"), dpi=110)
    plt.close(fig)


def plot_sweep(rows, scenes, device, out, sweep, xkey, xlabel, name, logx):
    fig, axes = figure_per_scene(scenes, f"GPU time vs {xlabel} ({device})")
    for ax, scene in zip(axes, scenes):
        sel = rows_of(rows, scene, sweep)
        for m in METHODS:
            rs = sorted((r for r in sel if r["method"] == m), key=xkey)
            ax.errorbar([xkey(r) for r in rs], [r["gpu_ms_median"] for r in rs],
                        yerr=[[r["gpu_ms_median"] - r["gpu_ms_p10"] for r in rs],
                              [r["gpu_ms_p90"] - r["gpu_ms_median"] for r in rs]],
                        fmt="o-", color=COLOURS[m], label=m, capsize=3)
        if logx:
            ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("GPU time per frame (ms; median, p10–p90)")
        ax.set_title(scene)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=110)
    plt.close(fig)


def plot_images(rows, scenes, out):
    scene = scenes[0]
    images = os.path.join(out, "images")
    ref = os.path.join(images, f"{scene}_reference.png")
    if not os.path.exists(ref):
        return
    fig, axes = plt.subplots(2, 4, figsize=(16, 6.5))
    reference = reference_of(rows_of(rows, scene, "tessellation"))
    fig.suptitle(f"{scene}: the base configuration; below, |error| against the {reference} reference "
                 "(black 0, blue, green, yellow, red ≥ 0.1; magenta: coverage differs)")
    for col, m in enumerate(METHODS):
        axes[0][col].imshow(mpimg.imread(os.path.join(images, f"{scene}_{m}.png")))
        axes[0][col].set_title(m)
        axes[1][col].imshow(mpimg.imread(os.path.join(images, f"{scene}_{m}_error.png")))
        axes[1][col].set_title(f"{m} error")
    axes[0][3].imshow(mpimg.imread(ref))
    axes[0][3].set_title(f"{reference} reference")
    axes[1][3].axis("off")
    for ax in axes.flat:
        ax.set_xticks([])
        ax.set_yticks([])
    fig.tight_layout()
    fig.savefig(os.path.join(out, "images.png"), dpi=90)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print("usage: plot_bench.py OUT_DIR", file=sys.stderr)
        return 2
    out = sys.argv[1]
    with open(os.path.join(out, "results.json")) as f:
        results = json.load(f)
    rows, device = results["rows"], results["device"]
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    if not scenes:
        print("plot_bench.py: no rows", file=sys.stderr)
        return 1
    plot_error_vs_time(rows, scenes, device, out)
    plot_silhouette(rows, scenes, device, out)
    plot_sweep(rows, scenes, device, out, "resolution", lambda r: r["width"] * r["height"], "pixels",
               "time_vs_resolution.png", True)
    plot_sweep(rows, scenes, device, out, "lights", lambda r: r["lights"], "point lights", "time_vs_lights.png",
               False)
    plot_images(rows, scenes, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
