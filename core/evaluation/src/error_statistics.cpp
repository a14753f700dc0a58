#include "mapstation/evaluation/error_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace mapstation::evaluation {

ErrorStatistics ErrorStatistics::of(const std::vector<double>& errors) {
  ErrorStatistics s;
  s.count = errors.size();
  if (errors.empty()) return s;
  const double n = static_cast<double>(errors.size());
  double sum = 0.0;
  for (const double e : errors) {
    sum += e;
    s.sse += e * e;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(s.sse / n);
  double squared_deviation = 0.0;
  for (const double e : errors) squared_deviation += (e - s.mean) * (e - s.mean);
  s.std_dev = std::sqrt(squared_deviation / n);
  const auto [lowest, highest] = std::minmax_element(errors.begin(), errors.end());
  s.min = *lowest;
  s.max = *highest;

  std::vector<double> sorted = errors;
  const std::size_t middle = sorted.size() / 2;
  std::nth_element(sorted.begin(), sorted.begin() + middle, sorted.end());
  s.median = sorted[middle];
  if (sorted.size() % 2 == 0) {
    // The lower middle value is the largest of the elements before the upper one.
    const double lower = *std::max_element(sorted.begin(), sorted.begin() + middle);
    s.median = 0.5 * (lower + s.median);
  }
  return s;
}

}  // namespace mapstation::evaluation
