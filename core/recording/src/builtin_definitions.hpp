#pragma once
// The standard definitions of the types MapStation decodes, for bags that store none (ROS 2
// SQLite3 bags before Jazzy) or store a definition that leaves a dependency out.
#include <string>

#include "message_definition.hpp"

namespace mapstation::recording::detail {

// The .msg text of `type` ("pkg/Type") for the flavor, or nullptr when we have none.
const char* builtinDefinition(const std::string& type, Flavor flavor);

}  // namespace mapstation::recording::detail
