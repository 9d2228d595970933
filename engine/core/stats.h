#pragma once
// Order statistics of measured samples: frame times (render --frames, the viewer, the accuracy
// bench, the performance programs) and per-pixel errors (image/metrics.h).
#include <span>
#include <vector>

namespace sl {

// The middle value, or the mean of the two middle values for an even count; 0 when empty.
double median(std::vector<double> values);

// Nearest-rank percentile: the value at 1-based rank ceil(percent/100 · n) of `values` in ascending
// order (rank 1 for percent 0; percent is clamped to 100), so that at least percent% of the values
// are <= the result and it is always one of them. For 100 values 0..99 the 99th percentile is 98.
// Reorders `values` (std::nth_element, O(n)). 0 when empty.
double nearestRankPercentile(std::span<double> values, unsigned percent);

} // namespace sl
