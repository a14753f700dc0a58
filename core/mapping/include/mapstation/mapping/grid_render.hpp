#pragma once
// A colour picture of a grid map for reports and the README: free white, occupied black,
// unknown gray, no-go cells tinted red, an optional path (e.g. the scan origins) in blue.
#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "mapstation/mapping/grid_diff.hpp"

namespace mapstation::mapping {

struct GridRenderOptions {
  int scale = 1;  // pixels per cell (>= 1)
  std::vector<Eigen::Vector2d> path;  // map coordinates, drawn as a polyline
};

// Writes a PNG (atomically); top image row = top grid row. Throws io::IoError on failure.
void writeGridPng(const std::filesystem::path& file, const GridLayers& layers, const GridRenderOptions& options = {});

}  // namespace mapstation::mapping
