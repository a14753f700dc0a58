#pragma once
// Durations for people: "0.4 s", "12.3 s", "4:07", "1:02:33". Used by the console progress line
// and the batch summary table so both read the same.
#include <string>

namespace mapstation::pipeline {

std::string formatDuration(double seconds);

}  // namespace mapstation::pipeline
