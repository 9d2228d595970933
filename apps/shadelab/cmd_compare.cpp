// shadelab compare A B: image metrics (engine/image/metrics.h) and an optional error heat-map.
// The metrics are information, not a verdict: exit 0 whenever the images were compared, 1 for an
// error (a missing or unreadable file, different sizes, a bad option), and 3 only when the caller
// asked for a gate with --max-error and the images fail it.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/shadelab/commands.h"
#include "core/text.h"
#include "image/image_io.h"
#include "image/metrics.h"

namespace sl::app {

namespace {

struct CompareCommandOptions {
  std::string a, b;
  std::string mask = "all";
  std::string heatmap;
  double heatmapMax = 0;
  double peak = 1.0;
  double maxError = 0;
  bool json = false;
  bool linear = false;
  CLI::Option *maxErrorOption = nullptr; // given or not: a gate only when asked for
  CLI::Option *heatmapMaxOption = nullptr;
};

CompareMask parseMask(const std::string &name) {
  if (name == "both") return CompareMask::BothCovered;
  if (name == "a") return CompareMask::ACovered;
  if (name == "b") return CompareMask::BCovered;
  return CompareMask::All; // CLI11 has already rejected anything else
}

// OpenImageIO's messages can span lines; the CLI promises one.
std::string oneLine(const std::string &message) { return sl::oneLine(message, {.breaks = "\n\r"}); }

Result<ImageFile> readInput(const std::string &path, bool linear) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Error{fmt::format("{}: no such file", path)};
  if (std::filesystem::is_directory(path, ec)) return Error{fmt::format("{}: is a folder", path)};
  Result<ImageFile> image = readImageFile(path, linear);
  if (!image) return Error{oneLine(image.error().message)};
  return image;
}

// Whose alpha is coverage: "both" (each file its own); "a" or "b" when the other file has no alpha
// channel (.hdr, .pfm, 8-bit) and takes that coverage (image/metrics.h adoptCoverage), so that its
// placeholder alpha of 1 does not make every background pixel a mismatch; "none" when neither has
// one (every pixel then counts as covered). Coverage mismatches are only counted for "both".
std::string shareCoverage(ImageFile &a, ImageFile &b) {
  if (a.hasAlpha && b.hasAlpha) return "both";
  if (a.hasAlpha) {
    adoptCoverage(b.image, a.image);
    return "a";
  }
  if (b.hasAlpha) {
    adoptCoverage(a.image, b.image);
    return "b";
  }
  return "none";
}

std::string coverageLine(const CompareCommandOptions &o, const std::string &from,
                         const ImageMetrics &m) {
  if (from == "both") return fmt::format("{} pixels (whole image)", m.coverageMismatch);
  if (from == "none")
    return "n/a (neither file has an alpha channel: every pixel counts as covered)";
  const bool fromA = from == "a";
  return fmt::format("n/a ({} has no alpha channel: both images use the coverage of {})",
                     fromA ? o.b : o.a, fromA ? o.a : o.b);
}

void printText(const CompareCommandOptions &o, const ImageF &a, const ImageMetrics &m,
               const std::string &coverageFrom) {
  std::printf("compared: %zu pixels (%ux%u, mask %s)\n", m.compared, a.width, a.height,
              o.mask.c_str());
  std::printf("rmse: %.6g\n", m.rmse);
  if (std::isinf(m.psnr))
    std::printf("psnr: inf dB (peak %g)\n", o.peak);
  else
    std::printf("psnr: %.4f dB (peak %g)\n", m.psnr, o.peak);
  std::printf("max: %.6g at (%u, %u)\n", m.maxAbs, m.worstX, m.worstY);
  std::printf("p99: %.6g\n", m.p99);
  std::printf("coverage mismatch: %s\n", coverageLine(o, coverageFrom, m).c_str());
  std::printf("non-finite: %zu pixels\n", m.nonFinite);
}

void printJson(const CompareCommandOptions &o, const ImageF &a, const ImageMetrics &m,
               const std::string &coverageFrom, bool gate, bool passed) {
  nlohmann::ordered_json j;
  j["a"] = o.a;
  j["b"] = o.b;
  j["width"] = a.width;
  j["height"] = a.height;
  j["mask"] = o.mask;
  j["peak"] = o.peak;
  j["compared"] = m.compared;
  j["rmse"] = m.rmse;
  // JSON has no infinity: null stands for +inf (no error).
  j["psnr"] = std::isinf(m.psnr) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(m.psnr);
  j["max_abs"] = m.maxAbs;
  j["worst_x"] = m.worstX;
  j["worst_y"] = m.worstY;
  j["p99"] = m.p99;
  // null: not available, a file had no alpha channel (coverage_from says whose coverage was used).
  j["coverage_mismatch"] = coverageFrom == "both" ? nlohmann::ordered_json(m.coverageMismatch)
                                                  : nlohmann::ordered_json(nullptr);
  j["coverage_from"] = coverageFrom;
  j["non_finite"] = m.nonFinite;
  if (gate) {
    j["max_error"] = o.maxError;
    j["within_max_error"] = passed;
  }
  std::printf("%s\n", j.dump(2).c_str());
}

int runCompare(const CompareCommandOptions &o) {
  if (!o.heatmap.empty())
    if (Result<void> ok = checkOutputPath(o.heatmap); !ok) return fail(ok.error().message);
  Result<ImageFile> fileA = readInput(o.a, o.linear);
  if (!fileA) return fail(fileA.error().message);
  Result<ImageFile> fileB = readInput(o.b, o.linear);
  if (!fileB) return fail(fileB.error().message);
  const std::string coverageFrom = shareCoverage(*fileA, *fileB);
  const ImageF *a = &fileA->image, *b = &fileB->image;
  Result<ImageMetrics> metrics = compareImages(*a, *b, parseMask(o.mask), o.peak);
  if (!metrics) return fail(fmt::format("{} vs {}: {}", o.a, o.b, metrics.error().message));
  const ImageMetrics &m = *metrics;

  const bool gate = o.maxErrorOption->count() > 0;
  // A NaN or Inf pixel has no error to compare against the limit, and a gate that passed it would
  // let a broken render through.
  const bool passed = !gate || (m.maxAbs <= o.maxError && m.nonFinite == 0);
  if (o.json)
    printJson(o, *a, m, coverageFrom, gate, passed);
  else
    printText(o, *a, m, coverageFrom);

  if (!o.heatmap.empty()) {
    const double scale = o.heatmapMaxOption->count() ? o.heatmapMax : gate ? o.maxError : m.maxAbs;
    if (Result<void> ok = writeImage(o.heatmap, errorHeatmap(*a, *b, scale)); !ok)
      return fail(ok.error().message);
  }
  if (!passed) {
    const std::string why =
        m.nonFinite ? fmt::format("{} NaN/Inf pixels", m.nonFinite)
                    : fmt::format("max error {:.6g} > --max-error {:.6g}", m.maxAbs, o.maxError);
    std::fprintf(stderr, "shadelab: compare: %s\n", why.c_str());
    return kExitMaxErrorExceeded;
  }
  return 0;
}

void defineCompareOptions(CLI::App &cmd, CompareCommandOptions &o) {
  cmd.add_option("a", o.a, "first image (e.g. the render)")->required();
  cmd.add_option("b", o.b, "second image (e.g. the reference)")->required();
  cmd.add_option("--mask", o.mask,
                 "pixels measured: all; both (covered in both: shading error inside the "
                 "silhouette); a or b (covered in that image). Coverage mismatches are counted "
                 "over the whole image regardless. A file without an alpha channel (.hdr, .pfm, "
                 "the 8-bit files shadelab writes) takes the other file's coverage, and mismatches "
                 "are n/a")
      ->check(CLI::IsMember({"all", "both", "a", "b"}))
      ->capture_default_str();
  cmd.add_option(
      "--heatmap", o.heatmap,
      "write an error heat-map (any format writeImage knows, e.g. .png): black at 0, "
      "blue, green, yellow, red at full scale; magenta coverage mismatch; white NaN/Inf");
  o.heatmapMaxOption =
      cmd.add_option("--heatmap-max", o.heatmapMax,
                     "error shown red in the heat-map; default --max-error if given, else the "
                     "measured max")
          ->check(finiteNumber(true));
  cmd.add_option("--peak", o.peak, "signal peak for PSNR = 20 log10(peak / rmse)")
      ->check(finiteNumber(false))
      ->capture_default_str();
  cmd.add_flag("--json", o.json,
               "print one JSON object instead of lines (psnr is null when the images are equal)");
  cmd.add_flag("--linear", o.linear, "8-bit files hold linear values: do not decode sRGB");
  o.maxErrorOption = cmd.add_option("--max-error", o.maxError,
                                    "gate for scripts: exit 3 when the max per-pixel error in "
                                    "the mask exceeds E or any pixel in it is NaN/Inf")
                         ->check(finiteNumber(true));
}

} // namespace

Command compareCommand(CLI::App &cmd) {
  return defineCommand(cmd, defineCompareOptions, runCompare);
}

} // namespace sl::app
