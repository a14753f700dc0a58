#pragma once
// Summary statistics of a list of per-pose errors, with the same definitions as evo's
// (population standard deviation, median averaging the two middle values of an even count).
#include <cstddef>
#include <vector>

namespace mapstation::evaluation {

struct ErrorStatistics {
  std::size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std_dev = 0.0;  // population (divides by count), like numpy.std
  double min = 0.0;
  double max = 0.0;
  double sse = 0.0;  // sum of squared errors

  // All fields stay zero for an empty list.
  static ErrorStatistics of(const std::vector<double>& errors);
};

}  // namespace mapstation::evaluation
