#pragma once
// The no-go mask layer under its mapping name; the type and its file format live in core/io
// (mapstation/io/nogo_mask_io.hpp), next to the grid map's reader.
#include "mapstation/io/nogo_mask_io.hpp"

namespace mapstation::mapping {

using io::NoGoMask;
using io::noGoMaskPathFor;
using io::readNoGoMaskFor;
using io::writeNoGoMaskFor;

}  // namespace mapstation::mapping
