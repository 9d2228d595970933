// shadelab reference SCENE -o OUT: the exact CPU reference image (analytic ray casting in double,
// engine/reference/exact_reference.h). Needs no GPU.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include <fmt/format.h>

#include "apps/shadelab/commands.h"
#include "image/image_io.h"
#include "reference/exact_reference.h"
#include "scene/scene_loader.h"

namespace sl::app {

namespace {

struct ReferenceOptions {
  std::string scene;
  std::string output;
  std::string size;
  unsigned spp = 1;
  unsigned threads = 0;
  bool linear = false;
};

// Largest samples per pixel accepted: 64 × 64.
constexpr unsigned kMaxSamplesPerPixel = 4096;

Result<std::pair<std::uint32_t, std::uint32_t>> parseSize(const std::string &text) {
  unsigned w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    return Error{fmt::format("--size: expected WIDTHxHEIGHT, got '{}'", text)};
  if (w < 1 || h < 1 || w > kMaxImageExtent || h > kMaxImageExtent)
    return Error{
        fmt::format("--size: {}x{} is outside 1..{} in each dimension", w, h, kMaxImageExtent)};
  return std::pair{std::uint32_t(w), std::uint32_t(h)};
}

// The n of an n×n sample grid with n² = spp, or 0 when spp is not a perfect square.
unsigned samplesPerAxis(unsigned spp) {
  const unsigned n = unsigned(std::lround(std::sqrt(double(spp))));
  return n * n == spp ? n : 0;
}

int runReference(const ReferenceOptions &o) {
  const unsigned perAxis = samplesPerAxis(o.spp);
  if (perAxis == 0)
    return fail(fmt::format("--spp: {} is not a perfect square (1, 4, 9, 16, ...)", o.spp));
  Result<Scene> loaded = loadSceneFile(o.scene);
  if (!loaded) return fail(loaded.error().message);
  Scene &scene = *loaded;
  if (!o.size.empty()) {
    auto size = parseSize(o.size);
    if (!size) return fail(size.error().message);
    scene.output.width = size->first;
    scene.output.height = size->second;
  }
  if (Result<void> ok = checkOutputPath(o.output); !ok) return fail(ok.error().message);

  const unsigned threads =
      o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  const ExactReferenceResult result =
      renderExactReference(scene, {.samplesPerAxis = perAxis, .threads = threads});
  std::printf("reference: %ux%u, %u spp, %.3f s (%u threads)\n", result.image.width,
              result.image.height, o.spp, result.seconds, threads);
  if (Result<void> written = writeImage(o.output, result.image, o.linear); !written)
    return fail(written.error().message);
  return 0;
}

} // namespace

Command addReferenceCommand(CLI::App &app) {
  auto o = std::make_shared<ReferenceOptions>();
  CLI::App *cmd = app.add_subcommand(
      "reference", "render the exact CPU reference image: rays cast in double precision against "
                   "the analytic surfaces (no tessellation, no GPU)");
  cmd->add_option("scene", o->scene, "scene file (JSON, docs/scene-format.md)")->required();
  cmd->add_option("-o,--output", o->output,
                  "output image; the extension picks the format: .exr/.hdr/.pfm hold linear float "
                  "RGBA (alpha = coverage) unclamped, others (.png, .jpg, ...) are 8-bit sRGB")
      ->required();
  cmd->add_option("--spp", o->spp,
                  "samples per pixel in total, a perfect square (1, 4, 9, 16, ...): N samples on "
                  "a sqrt(N) x sqrt(N) grid of sub-pixel centres, averaged (default 1: the pixel "
                  "centre)")
      ->check(CLI::Range(1u, kMaxSamplesPerPixel));
  cmd->add_option("--size", o->size, "override the output size, WIDTHxHEIGHT");
  cmd->add_option("--threads", o->threads, "worker threads (default: all hardware threads)")
      ->check(CLI::Range(1u, 1024u));
  cmd->add_flag("--linear", o->linear,
                "8-bit outputs hold the clamped linear values, not sRGB-encoded");
  return [o] { return runReference(*o); };
}

} // namespace sl::app
