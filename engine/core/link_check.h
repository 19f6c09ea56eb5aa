// The one rule for which links are allowed; the file loader, the graph at run time and the
// canvas all ask it, so they refuse the same links for the same reasons.
#pragma once

#include <optional>
#include <string>

#include "engine/core/port.h"

namespace skygraph {

struct LinkEnd {
  std::string label;  // "node.port", for the message
  const PortSpec* spec = nullptr;
  int existing_links = 0;  // links the port has already
};

// Nothing when `from` -> `to` may be linked; otherwise a message naming both ports and types.
std::optional<std::string> checkLink(const LinkEnd& from, const LinkEnd& to);

}  // namespace skygraph
