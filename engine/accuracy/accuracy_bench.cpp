#include "accuracy/accuracy_bench.h"

#include <algorithm>
#include <chrono>

#include <fmt/format.h>

#include "accuracy/bench_output.h"
#include "accuracy/effects.h"
#include "accuracy/sweeps.h"

namespace sl {

namespace fs = std::filesystem;

namespace {

// The sweeps' scenes (none when the sweeps are off), loaded before any GPU work.
Result<std::vector<BenchScene>> loadSweepScenes(const BenchOptions &o) {
  std::vector<fs::path> paths = o.scenes;
  if (paths.empty()) paths = {"data/scenes/bench_sphere.json", "data/scenes/default.json"};
  std::vector<BenchScene> scenes;
  if (!o.sweeps) return scenes;
  for (const fs::path &p : paths) {
    Result<BenchScene> s = loadBenchScene(p, o.load);
    if (!s) return s.error();
    scenes.push_back(std::move(*s));
  }
  return scenes;
}

Result<void> validationClean(const GpuSession &gpu) {
  if (validationMessages(gpu) > 0)
    return Error{
        fmt::format("{} Vulkan validation messages during the benchmark", validationMessages(gpu))};
  return {};
}

} // namespace

const char *toString(BenchReference reference) {
  switch (reference) {
  case BenchReference::Exact:
    return "exact";
  case BenchReference::RasterPhong:
    return "raster-phong";
  }
  return "?";
}

Result<BenchReport> runBench(const BenchOptions &o) {
  const auto t0 = std::chrono::steady_clock::now();
  Result<std::vector<BenchScene>> scenes = loadSweepScenes(o);
  if (!scenes) return scenes.error();
  std::error_code ec;
  fs::create_directories(o.outDir / "images", ec);
  if (ec) return Error{fmt::format("{}: cannot create: {}", o.outDir.string(), ec.message())};

  GpuSession gpu;
  if (Result<void> ok = startSession(gpu, o.device); !ok) return ok.error();
  BenchReport report;
  report.device = gpu.context.chosen.name;
  report.driver = gpu.context.chosen.driver;
  report.build = fmt::format("shadelab {}, {}", SHADELAB_VERSION, SHADELAB_BUILD_TYPE);
  const int warmup = o.quick ? 1 : o.warmup;
  Result<SweepResults> sweeps = runSweeps(
      gpu, *scenes,
      {.quick = o.quick, .warmup = warmup, .frames = o.quick ? std::min(o.frames, 5) : o.frames});
  if (!sweeps) return sweeps.error();
  report.rows = std::move(sweeps->rows);
  report.images = std::move(sweeps->images);
  if (o.effects) {
    Result<EffectsReport> effects =
        runEffects(gpu, o, warmup, o.quick ? std::min(o.frames, 3) : o.frames);
    if (!effects) return effects.error();
    report.effects = std::move(*effects);
  }
  for (const PipelineCreation &pc : gpu.renderer.creations)
    report.pipelineCreations.push_back({pc.name, pc.milliseconds});
  if (Result<void> ok = validationClean(gpu); !ok) return ok.error();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (Result<void> w = writeBenchOutputs(report, o.outDir); !w) return w.error();
  return report;
}

} // namespace sl
