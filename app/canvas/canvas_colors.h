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

// The WCAG contrast ratio of two colors, from 1 (same) to 21 (black on white).
double contrastRatio(const QColor& a, const QColor& b);
// `color` with its lightness moved away from `background` just far enough to reach `ratio`
// (WCAG asks 4.5 for text), keeping its hue, so that a category keeps its color on either theme.
QColor readableOn(const QColor& color, const QColor& background, double ratio = 4.5);

}  // namespace skygraph::app
