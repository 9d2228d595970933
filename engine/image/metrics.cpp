#include "image/metrics.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

// -ffast-math lets the compiler assume no NaN or Inf exists, which is exactly what nonFinite counts
// and what the heat-map paints white. The bit-pattern test below does not depend on it, but the
// metrics around it would silently change meaning.
#if defined(__FAST_MATH__) || defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#error "image/metrics.cpp must not be compiled with -ffast-math or -ffinite-math-only"
#endif

namespace sl {

namespace {

// An IEEE binary32 is NaN or Inf exactly when its 8 exponent bits are all ones. Tested on the bits
// so that no compiler flag can fold it to `true`.
bool isFiniteBits(float v) {
  constexpr std::uint32_t kExponent = 0x7f800000u;
  return (std::bit_cast<std::uint32_t>(v) & kExponent) != kExponent;
}

bool isFinitePixel(const glm::vec4 &p) {
  return isFiniteBits(p.r) && isFiniteBits(p.g) && isFiniteBits(p.b) && isFiniteBits(p.a);
}

bool covers(const glm::vec4 &p) { return p.a > 0.5f; } // false for a NaN alpha

bool inMask(CompareMask mask, bool coveredA, bool coveredB) {
  switch (mask) {
  case CompareMask::All:
    return true;
  case CompareMask::BothCovered:
    return coveredA && coveredB;
  case CompareMask::ACovered:
    return coveredA;
  case CompareMask::BCovered:
    return coveredB;
  }
  return true;
}

// Per-channel differences in double: two finite floats subtract without overflow or rounding
// trouble, and their squares cannot overflow.
glm::dvec3 channelDifferences(const glm::vec4 &a, const glm::vec4 &b) {
  return glm::abs(glm::dvec3(a) - glm::dvec3(b));
}

double pixelError(const glm::dvec3 &d) { return std::max({d.r, d.g, d.b}); }

// Black -> blue -> green -> yellow -> red, evenly spaced over t in [0, 1].
glm::vec4 heatRamp(double t) {
  static constexpr glm::vec3 kStops[] = {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};
  constexpr int kSegments = int(std::size(kStops)) - 1;
  const double s = std::clamp(t, 0.0, 1.0) * kSegments;
  const int i = std::min(int(s), kSegments - 1);
  const float f = float(s - i);
  return glm::vec4(glm::mix(kStops[i], kStops[i + 1], f), 1.0f);
}

} // namespace

double nearestRankPercentile(std::span<double> values, unsigned percent) {
  if (values.empty()) return 0;
  const std::size_t n = values.size();
  const std::size_t p = std::min(percent, 100u);
  // ceil(p·n / 100) in integers, so that 99 % of 100 is rank 99 and not 98.99999… rounded up.
  const std::size_t rank = std::max<std::size_t>(1, (p * n + 99) / 100);
  const auto nth = values.begin() + std::ptrdiff_t(rank - 1);
  std::nth_element(values.begin(), nth, values.end());
  return *nth;
}

Result<ImageMetrics> compareImages(const ImageF &a, const ImageF &b, CompareMask mask,
                                   double peak) {
  if (a.width != b.width || a.height != b.height)
    return Error{
        fmt::format("images differ in size: {}x{} vs {}x{}", a.width, a.height, b.width, b.height)};
  if (!(peak > 0) || !std::isfinite(peak))
    return Error{fmt::format("PSNR peak must be a positive number, got {}", peak)};

  ImageMetrics m;
  std::vector<double> errors; // per finite pixel in the mask, for p99
  errors.reserve(a.pixels.size());
  double sumSquares = 0;
  bool haveWorst = false;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const glm::vec4 &pa = a.pixels[i], &pb = b.pixels[i];
    const bool coveredA = covers(pa), coveredB = covers(pb);
    if (coveredA != coveredB) ++m.coverageMismatch;
    if (!inMask(mask, coveredA, coveredB)) continue;
    ++m.compared;
    if (!isFinitePixel(pa) || !isFinitePixel(pb)) {
      ++m.nonFinite;
      continue;
    }
    const glm::dvec3 d = channelDifferences(pa, pb);
    sumSquares += glm::dot(d, d);
    const double e = pixelError(d);
    errors.push_back(e);
    if (!haveWorst || e > m.maxAbs) {
      haveWorst = true;
      m.maxAbs = e;
      m.worstX = std::uint32_t(i % a.width);
      m.worstY = std::uint32_t(i / a.width);
    }
  }
  const std::size_t finite = errors.size();
  m.rmse = finite ? std::sqrt(sumSquares / (3.0 * double(finite))) : 0.0;
  m.psnr = m.rmse > 0 ? 20.0 * std::log10(peak / m.rmse) : std::numeric_limits<double>::infinity();
  m.p99 = nearestRankPercentile(errors, 99);
  return m;
}

ImageF errorHeatmap(const ImageF &a, const ImageF &b, double maxError) {
  if (a.width != b.width || a.height != b.height) return ImageF{};
  ImageF heat = makeImage(a.width, a.height, glm::vec4(0, 0, 0, 1));
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const glm::vec4 &pa = a.pixels[i], &pb = b.pixels[i];
    glm::vec4 &out = heat.pixels[i];
    if (!isFinitePixel(pa) || !isFinitePixel(pb)) {
      out = glm::vec4(1, 1, 1, 1);
    } else if (covers(pa) != covers(pb)) {
      out = glm::vec4(1, 0, 1, 1);
    } else {
      const double e = pixelError(channelDifferences(pa, pb));
      const double t = maxError > 0 ? e / maxError : (e > 0 ? 1.0 : 0.0);
      out = heatRamp(t);
    }
  }
  return heat;
}

} // namespace sl
