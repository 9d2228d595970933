#pragma once
// Image comparison in linear float, for the benchmarks, the checker and `shadelab compare`.
// Errors are per pixel: the largest absolute difference over R, G and B. Pixels are split by
// coverage (alpha > 0.5): where exactly one image covers the pixel it is a silhouette (coverage)
// mismatch and counts separately from the shading error.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/result.h"
#include "core/float_image.h"

namespace sl {

enum class CompareMask {
  All,         // every pixel
  BothCovered, // only where both images cover the pixel (shading error inside the silhouette)
  ACovered,    // where image A covers the pixel
  BCovered,
};

// Pixels with NaN or Inf in any channel (RGBA) of either image are counted in `nonFinite` and left
// out of rmse, maxAbs and p99, so that one bad pixel reports itself instead of poisoning the rest.
// rmse divides by 3 × (compared − nonFinite): every finite pixel in the mask contributes its three
// RGB differences. With no finite pixel in the mask (an empty mask included) rmse, maxAbs and p99
// are 0 and psnr is +inf; check `compared` and `nonFinite`.
struct ImageMetrics {
  std::size_t compared = 0;             // pixels in the mask
  double rmse = 0;                      // sqrt(mean over compared pixels and RGB channels of d²)
  double psnr = 0;                      // 20·log10(peak / rmse); +inf when rmse = 0
  double maxAbs = 0;                    // max per-pixel error
  double p99 = 0;                       // 99th percentile of per-pixel error (nearest rank)
  std::uint32_t worstX = 0, worstY = 0; // the first pixel (row-major) whose error is maxAbs
  std::size_t coverageMismatch = 0;     // pixels covered in exactly one image (whole image)
  std::size_t nonFinite = 0;            // pixels with NaN or Inf in either image (in the mask)
};

// Fails when the sizes differ or `peak` is not a positive finite number. `peak` is the signal peak
// for PSNR (1 for [0,1] images).
Result<ImageMetrics> compareImages(const ImageF &a, const ImageF &b,
                                   CompareMask mask = CompareMask::All, double peak = 1.0);

// A heat-map of the per-pixel error: black = 0, through blue, green, yellow to red at `maxError`
// (and above); coverage mismatches magenta; pixels with NaN or Inf white (before either). The ramp
// is piecewise linear through black, blue, green, yellow and red at error/maxError = 0, ¼, ½, ¾, 1;
// maxError <= 0 makes every non-zero error red. Opaque, for writing as PNG. The images must have
// the same size (compareImages checks it); otherwise the result is empty (0×0).
ImageF errorHeatmap(const ImageF &a, const ImageF &b, double maxError);

// Nearest-rank percentile: the value at 1-based rank ceil(percent/100 · n) of `values` in ascending
// order (rank 1 for percent 0; percent is clamped to 100), so that at least percent% of the values
// are <= the result and it is always one of them. For 100 values 0..99 the 99th percentile is 98.
// Reorders `values` (std::nth_element, O(n)). 0 when empty.
double nearestRankPercentile(std::span<double> values, unsigned percent);

} // namespace sl
