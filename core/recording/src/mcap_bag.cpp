// Placeholder until the reader is built: says so and fails.
#include "bag_formats.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::recording::detail {

std::unique_ptr<BagReader> openMcapBag(const std::filesystem::path& file) {
  io::fail(file, "reading MCAP files is not built yet");
}

}  // namespace mapstation::recording::detail
