#pragma once
// The per-format readers behind openBag (bag.cpp picks one from the file's first bytes).
#include <filesystem>
#include <memory>

#include "mapstation/recording/bag.hpp"

namespace mapstation::recording::detail {

std::unique_ptr<BagReader> openRos1Bag(const std::filesystem::path& file);    // ros1_bag.cpp
std::unique_ptr<BagReader> openMcapBag(const std::filesystem::path& file);    // mcap_bag.cpp
std::unique_ptr<BagReader> openSqliteBag(const std::filesystem::path& file);  // sqlite_bag.cpp

}  // namespace mapstation::recording::detail
