#pragma once
// The picture's signature: a 64-bit mix of everything render() reads, so an unchanged frame can
// be kept (render on demand). Plain data only; the line vertices are hashed whole (they are few
// and carry the animation), point data and grid cells by their revision and identity (the
// renderer uploads on those too, so data changed under the same revision would not be drawn
// anyway).
#include <cstdint>

#include <Eigen/Core>

#include "mapstation/gui/scene.hpp"

namespace mapstation::gui {

// Everything but the budget (a refinement adds points to a frame of the same base).
std::uint64_t signatureOf(const Scene& scene, const Eigen::Matrix4f& view_projection, int width, int height, bool pick_ids);

}  // namespace mapstation::gui
