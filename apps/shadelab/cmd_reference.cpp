// shadelab reference SCENE -o OUT: the exact CPU reference image (analytic ray casting in double,
// engine/reference/exact_reference.h). Needs no GPU.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <utility>

#include <fmt/format.h>

#include "apps/shadelab/commands.h"
#include "image/image_io.h"
#include "reference/exact_reference.h"
#include "render/output_provenance.h"
#include "shading/display.h"
#include "io/scene_loader.h"

namespace sl::app {

namespace {

struct ReferenceOptions {
  std::string scene;
  std::string output;
  std::string size;
  unsigned spp = 1;
  unsigned threads = 0;
  bool linear = false;
  std::string assetRoot;
  std::vector<std::string> overrides; // -D
  DisplayOptions display;
};

// Largest samples per pixel accepted: 64 × 64.
constexpr unsigned kMaxSamplesPerPixel = 4096;

// The n of an n×n sample grid with n² = spp, or 0 when spp is not a perfect square.
unsigned samplesPerAxis(unsigned spp) {
  const unsigned n = unsigned(std::lround(std::sqrt(double(spp))));
  return n * n == spp ? n : 0;
}

int runReference(const ReferenceOptions &o) {
  const unsigned perAxis = samplesPerAxis(o.spp);
  if (perAxis == 0)
    return fail(fmt::format("--spp: {} is not a perfect square (1, 4, 9, 16, ...)", o.spp));
  Result<Scene> loaded = loadSceneFile(o.scene, loadOptions(o.assetRoot, o.overrides));
  if (!loaded) return fail(loaded.error().message);
  Scene &scene = *loaded;
  if (Result<void> ok = exactReferenceSupports(scene); !ok) return fail(ok.error().message);
  if (Result<void> ok = applySize(o.size, scene.output); !ok) return fail(ok.error().message);
  applyDisplayOptions(o.display, scene.output);
  if (Result<void> ok = checkOutputPath(o.output); !ok) return fail(ok.error().message);

  const unsigned threads =
      o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  ExactReferenceResult result =
      renderExactReference(scene, {.samplesPerAxis = perAxis, .threads = threads});
  std::printf("reference: %ux%u, %u spp, %.3f s (%u threads)\n", result.image.width,
              result.image.height, o.spp, result.seconds, threads);
  // 8-bit outputs get the display transform on the CPU, with the shaders' own code (display.h).
  if (!isFloatImageFormat(o.output)) applyDisplayTransform(scene.output, result.image);
  Provenance provenance = sceneProvenance(scene, std::nullopt);
  provenance.command = "reference";
  provenance.scene = o.scene;
  provenance.overrides = o.overrides;
  provenance.shading = "exact reference (rays cast against the analytic surfaces)";
  provenance.camera = "scene";
  provenance.samples = o.spp;
  provenance.device = fmt::format("CPU ({} threads)", threads);
  if (Result<void> written = writeImage(o.output, result.image, o.linear, provenance); !written)
    return fail(written.error().message);
  return 0;
}

void defineReferenceOptions(CLI::App &cmd, ReferenceOptions &o) {
  addSceneArgument(cmd, o.scene, "scene file (JSON, docs/scene-format.md)");
  addOutputOption(cmd, o.output,
                  "output image; the extension picks the format: linear float, unclamped, in .exr "
                  "(RGBA as computed, alpha = coverage), .pfm (RGB as computed) and .hdr (RGB "
                  "within 2^-7 of the pixel's largest channel: RGBE); others (.png, .jpg, ...) "
                  "are 8-bit sRGB, after output.exposure and output.tonemap");
  cmd.add_option("--spp", o.spp,
                 "samples per pixel in total, a perfect square (1, 4, 9, 16, ...): N samples on "
                 "a sqrt(N) x sqrt(N) grid of sub-pixel centres, averaged (default 1: the pixel "
                 "centre)")
      ->check(CLI::Range(1u, kMaxSamplesPerPixel));
  addOutputSizeOption(cmd, o.size);
  cmd.add_option("--threads", o.threads, "worker threads (default: all hardware threads)")
      ->check(CLI::Range(1u, 1024u));
  addLinearFlag(cmd, o.linear);
  addDisplayOptions(cmd, o.display);
  addAssetRootOption(cmd, o.assetRoot);
  addOverrideOption(cmd, o.overrides);
}

} // namespace

Command referenceCommand(CLI::App &cmd) {
  return defineCommand(cmd, defineReferenceOptions, runReference);
}

} // namespace sl::app
