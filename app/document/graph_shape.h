// The shape a graph file must have before the editor can hold it: every value the document,
// the canvas and the composite tools read is of the type they read it as. A file of another
// shape is refused whole, with where and why, instead of aborting the app half-way through
// loading (the engine's loader reports the same files as problems and exits 2).
#pragma once

#include <optional>
#include <string>

#include "engine/core/json_value.h"

namespace skygraph::app {

struct ShapeError {
  std::string pointer;  // JSON pointer of the offending value, "" for the document
  std::string message;
};

std::optional<ShapeError> checkGraphShape(const Json& doc);
// One composite's definition, as found inline or in a library file.
std::optional<ShapeError> checkCompositeShape(const Json& def);

}  // namespace skygraph::app
