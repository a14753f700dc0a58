// Placeholder until the reader is built: says so and fails.
#include "bag_formats.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::recording::detail {

std::unique_ptr<BagReader> openSqliteBag(const std::filesystem::path& file) {
  io::fail(file, "reading ROS 2 SQLite3 bags is not built yet");
}

}  // namespace mapstation::recording::detail
