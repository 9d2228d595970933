#pragma once
// The accuracy-vs-time benchmark behind `shadelab bench` (docs/benchmarks.md): every scene with
// every pipeline across three sweeps around a base configuration (1280×720, 8 point lights,
// spheres at 64×32):
//   tessellation: every sphere at 8×4 … 1024×512 (icospheres at levels 0 … 7),
//   resolution:   320×240 … 1920×1080,
//   lights:       1, 8, 32.
// Lights: each configuration keeps the scene's ambient lights and replaces the others with N point
// lights on a ring above the scene's centre (deterministic), so every scene sweeps the same way.
// For each configuration it measures GPU time per frame (timestamp queries; median, 10th and 90th
// percentile after warm-up), CPU time per frame (record + submit + wait), pipeline statistics, and
// the error against the exact reference (engine/reference/exact_reference.h, 1 sample per pixel):
// shading error where both cover the pixel, silhouette error as the count of pixels whose coverage
// differs.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/result.h"
#include "gpu/timestamps.h"
#include "image/metrics.h"
#include "scene/scene.h"

namespace sl {

struct BenchOptions {
  std::vector<std::filesystem::path> scenes; // empty: data/scenes/bench_sphere.json, default.json
  std::filesystem::path outDir = "bench-out";
  bool quick = false; // fewer levels, one small resolution, 5 frames: under a minute (CI)
  int frames = 20;    // timed frames per configuration (after `warmup`)
  int warmup = 3;
  std::string device;
  bool validation = false;
};

struct BenchRow {
  std::string scene; // file stem
  std::string sweep; // "tessellation", "resolution" or "lights"
  ShadingMethod method;
  std::uint32_t width, height;
  std::uint32_t segments, rings; // of the spheres (icospheres: rings = 0, segments = level)
  std::uint64_t triangles;
  std::uint32_t lights; // point lights (ambient lights not counted)
  double gpuMedianMs, gpuP10Ms, gpuP90Ms, cpuMedianMs, firstFrameMs;
  PipelineStats statistics;
  ImageMetrics shading;       // against the exact reference, where both cover the pixel
  std::size_t silhouette = 0; // pixels covered in exactly one of render and reference
  double referenceSeconds = 0;
};

struct BenchReport {
  std::string device, driver, build;
  std::vector<BenchRow> rows;
  std::vector<std::pair<std::string, double>> pipelineCreations; // name, ms
  double seconds = 0;
};

// Runs the benchmark and writes results.json, results.csv, report.md, images/ and (through
// scripts/plot_bench.py, copied beside the executable) the PNG plots into options.outDir.
Result<BenchReport> runBench(const BenchOptions &options);

} // namespace sl
