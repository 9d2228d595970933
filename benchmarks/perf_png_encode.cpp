// perf_png_encode (a performance program): what an 8-bit PNG frame costs to encode, the old way
// and the new.
//   - OpenImageIO (libpng + zlib) exactly as image_io.cpp called it before engine/image/
//     png_encoder.h: png:compressionLevel, and png:filter = PNG_FILTER_NONE at levels 0-1;
//     written to a file (OpenImageIO has no in-memory PNG path here), so it includes the write;
//   - the libdeflate encoder in memory (encodePng) with its level's filter, and through
//     writeImageRgb8 to a file (the batch's path: encode, temporary file, rename);
//   - every row filter at levels 1, 6 and 9 (encodePng in memory), for choosing pngFilterForLevel.
// Prints the best of N runs in ms (single-threaded) and the bytes; asserts nothing (machines are
// shared and noisy).
//   perf_png_encode [--image FILE] [--repeat N] [--dir DIR]
// FILE is any image OpenImageIO reads: 8-bit files are taken as they are, float ones (.exr) are
// sRGB-encoded as `shadelab render` would write them. Without one, a synthetic 1280x720 frame
// (smooth gradients, flat areas and a little noise, like a render) is used.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <time.h>

#include "benchmarks/perf_cli.h"
#include "image/image_io.h"
#include "image/png_encoder.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

struct Frame {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> rgb; // tightly packed, rows top to bottom
};

struct Options {
  fs::path image;
  int repeat = 15;
  fs::path dir; // --dir
};

[[noreturn]] void fail(const std::string &message) {
  std::fprintf(stderr, "perf_png_encode: %s\n", message.c_str());
  std::exit(1);
}

Frame readFrame(const fs::path &path) {
  Frame f;
  if (sl::isFloatImageFormat(path)) {
    sl::Result<sl::ImageF> image = sl::readImage(path);
    if (!image) fail(image.error().message);
    f.width = image->width, f.height = image->height;
    for (const glm::vec4 &p : image->pixels)
      for (int c = 0; c < 3; ++c)
        f.rgb.push_back(std::uint8_t(std::lround(sl::linearToSrgb(p[c]) * 255.0f)));
    return f;
  }
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) fail(path.string() + ": " + OIIO::geterror());
  f.width = std::uint32_t(in->spec().width), f.height = std::uint32_t(in->spec().height);
  f.rgb.resize(std::size_t(f.width) * f.height * 3);
  // Channels 0-2 as 8-bit; a grey file is read as one channel and spread.
  const int channels = std::min(in->spec().nchannels, 3);
  std::vector<std::uint8_t> px(std::size_t(f.width) * f.height * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, px.data()))
    fail(path.string() + ": " + in->geterror());
  for (std::size_t i = 0; i < std::size_t(f.width) * f.height; ++i)
    for (int c = 0; c < 3; ++c) f.rgb[3 * i + c] = px[i * channels + std::min(c, channels - 1)];
  return f;
}

// A sky gradient over a flat floor, a smoothly shaded disc, and ±1 noise on the disc (dithering
// and shading noise make real frames less compressible than pure gradients).
Frame syntheticFrame() {
  Frame f{1280, 720, {}};
  f.rgb.resize(std::size_t(f.width) * f.height * 3);
  std::uint32_t state = 1;
  for (std::uint32_t y = 0; y < f.height; ++y)
    for (std::uint32_t x = 0; x < f.width; ++x) {
      float r, g, b;
      const float dx = (float(x) - 640.0f) / 250.0f, dy = (float(y) - 330.0f) / 250.0f;
      if (dx * dx + dy * dy < 1.0f) {
        const float lit = std::max(0.0f, 0.6f * std::sqrt(1.0f - dx * dx - dy * dy) - 0.5f * dx);
        state = state * 1664525u + 1013904223u;
        const float noise = float(int(state >> 30) - 1) / 255.0f;
        r = 0.8f * lit + noise, g = 0.3f * lit + noise, b = 0.2f * lit + 0.05f;
      } else if (y > 500) {
        r = g = b = 0.25f;
      } else {
        const float t = float(y) / 500.0f;
        r = 0.2f + 0.3f * t, g = 0.3f + 0.3f * t, b = 0.6f + 0.2f * t;
      }
      const float v[3] = {r, g, b};
      for (int c = 0; c < 3; ++c)
        f.rgb[(std::size_t(y) * f.width + x) * 3 + c] =
            std::uint8_t(std::lround(sl::linearToSrgb(v[c]) * 255.0f));
    }
  return f;
}

// This thread's CPU time (user + system) in ms: on a shared machine a run that lost the CPU to
// another process shows it in wall time, not here.
double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

struct Sample {
  double bestMs = 1e30, bestCpuMs = 1e30;
  std::size_t bytes = 0;
};

template <class F> Sample bestOf(int repeat, F &&run) {
  Sample s;
  for (int i = 0; i < repeat; ++i) {
    const double cpu0 = threadCpuMs();
    const Clock::time_point t0 = Clock::now();
    s.bytes = run();
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    s.bestMs = std::min(s.bestMs, ms);
    s.bestCpuMs = std::min(s.bestCpuMs, threadCpuMs() - cpu0);
  }
  return s;
}

// The old path, attribute for attribute as image_io.cpp set them (8 = libpng's PNG_FILTER_NONE).
std::size_t writeWithOpenImageIO(const Frame &f, const fs::path &path, int level) {
  auto out = OIIO::ImageOutput::create(path.string());
  OIIO::ImageSpec spec(int(f.width), int(f.height), 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  if (level >= 0) spec.attribute("png:compressionLevel", std::min(level, 9));
  if (level >= 0 && level <= 1) spec.attribute("png:filter", 8);
  if (!out || !out->open(path.string(), spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, f.rgb.data()) || !out->close())
    fail(path.string() + ": OpenImageIO could not write it");
  return std::size_t(fs::file_size(path));
}

std::size_t encodeInMemory(const Frame &f, int level, sl::PngFilter filter) {
  const sl::PngPixels pixels{.bytes = f.rgb, .width = f.width, .height = f.height, .channels = 3};
  sl::Result<std::vector<std::uint8_t>> png =
      sl::encodePng(pixels, {.level = level, .filter = filter});
  if (!png) fail(png.error().message);
  return png->size();
}

void printRow(const char *path, int level, const std::string &filter, const Sample &s,
              std::size_t rawBytes) {
  std::printf("%-26s %5d  %-9s %8.2f %8.2f %10zu %7.2f%%\n", path, level, filter.c_str(), s.bestMs,
              s.bestCpuMs, s.bytes, 100.0 * double(s.bytes) / double(rawBytes));
}

void defineOptions(CLI::App &app, Options &o) {
  app.add_option("--image", o.image,
                 "the frame: any image OpenImageIO reads (default: a synthetic 1280x720 frame)")
      ->check(CLI::ExistingFile);
  app.add_option("--repeat", o.repeat, "runs per measurement; the best is printed")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  sl::perf::addScratchFolderOption(app, o.dir, "shadelab_perf_png_encode", "the files written");
}

} // namespace

int main(int argc, char **argv) {
  CLI::App app{"what an 8-bit PNG frame costs to encode: OpenImageIO against the libdeflate "
               "encoder, per level and row filter (a performance program)",
               "perf_png_encode"};
  Options o;
  defineOptions(app, o);
  if (std::optional<int> exit = sl::perf::parseCommandLine(app, argc, argv)) return *exit;
  const Frame f = o.image.empty() ? syntheticFrame() : readFrame(o.image);
  fs::create_directories(o.dir);
  const std::size_t raw = f.rgb.size();
  std::printf("frame: %s, %ux%u RGB (%zu bytes raw); best of %d runs, wall and thread CPU time, "
              "single-threaded\n",
              o.image.empty() ? "synthetic" : o.image.string().c_str(), f.width, f.height, raw,
              o.repeat);
  std::printf("%-26s %5s  %-9s %8s %8s %10s %8s\n", "path", "level", "filter", "wall ms", "cpu ms",
              "bytes", "of raw");
  for (int level : {0, 1, 6, 9}) {
    const fs::path oldFile = o.dir / "oiio.png", newFile = o.dir / "new.png";
    printRow("OpenImageIO (to file)", level, level <= 1 ? "none" : "libpng",
             bestOf(o.repeat, [&] { return writeWithOpenImageIO(f, oldFile, level); }), raw);
    const std::string filter(sl::toString(sl::pngFilterForLevel(level)));
    printRow("encodePng (in memory)", level, filter,
             bestOf(o.repeat, [&] { return encodeInMemory(f, level, sl::PngFilter::ByLevel); }),
             raw);
    printRow("writeImageRgb8 (to file)", level, filter,
             bestOf(o.repeat,
                    [&] {
                      if (sl::Result<void> ok =
                              sl::writeImageRgb8(newFile, f.width, f.height, f.rgb, level);
                          !ok)
                        fail(ok.error().message);
                      return std::size_t(fs::file_size(newFile));
                    }),
             raw);
  }
  std::printf("\nrow filters, encodePng in memory:\n");
  for (int level : {1, 6, 9})
    for (sl::PngFilter filter :
         {sl::PngFilter::None, sl::PngFilter::Sub, sl::PngFilter::Up, sl::PngFilter::Average,
          sl::PngFilter::Paeth, sl::PngFilter::Adaptive})
      printRow("encodePng", level, std::string(sl::toString(filter)),
               bestOf(o.repeat, [&] { return encodeInMemory(f, level, filter); }), raw);
  fs::remove_all(o.dir);
  return 0;
}
