#pragma once
// The effects section of the accuracy bench (accuracy_bench.h, docs/benchmarks.md "Effects on
// demand"): what shadows, the environment and MSAA cost used and unused, pipeline creation with a
// cold and a warm cache, shadow-map resolution against shadow rays, MSAA's edge error.
#include "accuracy/accuracy_bench.h"
#include "render/gpu_session.h"

namespace sl {

// On data/scenes/default.json (and box_on_plane.json for the shadow-map rows). The
// pipeline-creation rows run in sessions of their own, with SHADELAB_PIPELINE_CACHE and
// MESA_SHADER_CACHE_DIR set to a temporary folder meanwhile.
Result<EffectsReport> runEffects(GpuSession &gpu, const BenchOptions &options, int warmup,
                                 int frames);

} // namespace sl
