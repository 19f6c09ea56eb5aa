// Composite modules in the editor: grouping a selection into a new composite, ungrouping an
// instance back into its nodes. Both are transforms of the whole document (the engine format),
// made undoable by ReplaceDocumentCommand.
#pragma once

#include <QString>
#include <QStringList>
#include <optional>

#include "engine/core/json_value.h"

namespace skygraph::app {

// Moves the nodes `ids` into a new inline composite `name` and puts one instance of it,
// `instance_id`, in their place. Links that cross the boundary go through exported ports named
// after the inner port ("node_port"); "$param" references of the moved nodes become composite
// parameters fed by the instance. An error text instead when the selection can't be grouped.
std::optional<Json> groupNodes(const Json& doc, const QStringList& ids, const QString& name,
                               const QString& instance_id, QString* error);

// Replaces the composite instance `instance_id` by copies of the nodes and links of its
// `definition`, named "instance_inner", with the instance's parameter values put in place of the
// definition's "$param" references.
std::optional<Json> ungroupNode(const Json& doc, const QString& instance_id, const Json& definition,
                                QString* error);

}  // namespace skygraph::app
