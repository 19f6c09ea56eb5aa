// A node type's help as a page people read: what it does (with the thesis's equations where its
// help names them), its ports and its parameters with types, defaults, ranges and units.
#pragma once

#include <QString>

#include "engine/core/registry.h"

namespace skygraph::app {

QString nodeHelpHtml(const NodeType& type);

}  // namespace skygraph::app
