// Layered placement of a graph, left to right in data-flow order: each node goes in the column
// of its longest data path from a source, columns are ordered to cross few links (barycenter
// sweeps), and nodes are spaced by their real sizes. Event links order nodes within a column but
// never push a node into a later one: the loop that drives every learner would otherwise drag
// the whole graph a column right. No scene and no widget, so that it is tested on its own.
#pragma once

#include <QPointF>
#include <QSizeF>
#include <vector>

namespace skygraph::app {

struct LayoutEdge {
  int from = 0;  // indices into the node list
  int to = 0;
  bool data = true;  // false for an event link
  // Where the link meets each node, down from its top; straightens links between columns.
  double from_y = 0;
  double to_y = 0;
};

struct LayoutOptions {
  double column_gap = 90;
  double row_gap = 36;
};

// The top-left corner of every node, in the order of `sizes`. The same input gives the same
// output; with no data cycle every data link goes from a column to a later one.
std::vector<QPointF> layeredLayout(const std::vector<QSizeF>& sizes,
                                   const std::vector<LayoutEdge>& edges,
                                   const LayoutOptions& options = {});

// The column each node gets (exposed for tests and for placing one new node).
std::vector<int> layoutLayers(int node_count, const std::vector<LayoutEdge>& edges);

}  // namespace skygraph::app
