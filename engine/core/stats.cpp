#include "core/stats.h"

#include <algorithm>
#include <cstddef>

namespace sl {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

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

} // namespace sl
