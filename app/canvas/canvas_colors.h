// The canvas's colors: one per value type and one per node category, the same in every session
// and on every machine, so that people learn them.
#pragma once

#include <QColor>
#include <QString>

namespace skygraph::app {

// A port's and a link's color, from its value type's name.
QColor typeColor(const QString& type_name);

// The band at the top of a node, from its type's category.
QColor categoryColor(const QString& category);

}  // namespace skygraph::app
