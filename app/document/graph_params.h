// Renaming and removing a graph parameter in a graph file's JSON, with the nodes that use it:
// a rename follows into every "$name" reference, a removal writes the value in its place.
#pragma once

#include <string>

#include "engine/core/json_value.h"

namespace skygraph::app {

Json renameGraphParameter(const Json& graph, const std::string& from, const std::string& to);
Json removeGraphParameter(const Json& graph, const std::string& name);

}  // namespace skygraph::app
