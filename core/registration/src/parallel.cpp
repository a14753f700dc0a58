#include "parallel.hpp"

#include <tbb/info.h>

#include <algorithm>

#include "mapstation/registration/preprocessing.hpp"

namespace mapstation::registration {

int resolveThreads(int threads) { return threads <= 0 ? std::max(1, tbb::info::default_concurrency()) : threads; }

namespace detail {

Parallel::Parallel(int threads) : threads_(resolveThreads(threads)) {
  if (threads_ > 1) arena_.emplace(threads_);
}

}  // namespace detail
}  // namespace mapstation::registration
