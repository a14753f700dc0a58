#pragma once
// Internal to place recognition: a bird's-eye check of a Scan Context match. Each scan keeps the
// cells (of a 2D grid in its levelled frame) that hold structure (points well above the floor:
// walls, poles, vegetation, not the ground, which overlaps at any offset). A match's yaw turns the
// later scan's cells into the earlier frame; a search over the translations on the cell grid finds
// the offset where most of them land on structure of the earlier scan. That share is a cheap
// first check of the match, and the offset is the translation of the guess.
#include <Eigen/Core>
#include <vector>

namespace mapstation::registration::detail {

// Centres of the occupied cells (each once, sorted) of the points whose height above floor_z lies
// in [min_height, max_height] and whose horizontal range is below max_radius.
std::vector<Eigen::Vector2f> structureCells(const std::vector<Eigen::Vector3d>& levelled, double floor_z,
                                            double min_height, double max_height, double max_radius, double cell);

struct BevAlignment {
  double overlap = 0.0;  // share of the later scan's cells that land on an earlier one
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();  // p_earlier = Rz(yaw) p_later + translation
};

// Searches the translations within search_radius in steps of `cell`. Deterministic: among equal
// overlaps the smallest offset wins. Empty inputs give overlap 0.
BevAlignment alignCells(const std::vector<Eigen::Vector2f>& earlier, const std::vector<Eigen::Vector2f>& later,
                        double yaw, double cell, double search_radius);

}  // namespace mapstation::registration::detail
