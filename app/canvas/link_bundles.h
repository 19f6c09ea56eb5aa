// Edge bundling for the canvas: links that leave one node and go the same way share a trunk.
// Each link of a kind (data or event) meets the other links of its kind leaving its node at a
// hub just outside that node, runs part of the way towards where they go on average, and so
// on at the other end; the path runs straight along that trunk and curves into the hubs.
// Compatibility by direction and length decides how hard a link is pulled, so links from one
// node that go opposite ways stay apart. Closed form, three passes over the links, no
// iteration: the same answer every time, and cheap enough for every mouse move of a drag.
#pragma once

#include <QPainterPath>
#include <QPointF>
#include <optional>
#include <vector>

namespace skygraph::app {

// One link as bundling sees it: its two port anchors, its two nodes (any ids the caller
// chooses, such as their items' addresses), and its kind, since data and events never share
// a trunk.
struct BundleInput {
  QPointF from;
  QPointF to;
  quintptr from_node = 0;
  quintptr to_node = 0;
  bool event = false;
};

// The inner control points of a bundled link, between its two ports.
struct BundleRoute {
  QPointF source_hub;
  QPointF source_trunk;
  QPointF target_trunk;
  QPointF target_hub;
  bool operator==(const BundleRoute&) const = default;
};

// A route for each input in order, or none for a link that runs backwards or is too short to
// bundle: those keep their own curve.
std::vector<std::optional<BundleRoute>> bundleRoutes(const std::vector<BundleInput>& links);

// Whether a link from `a` to `b` runs far enough forwards to be bundled.
bool bundles(const QPointF& a, const QPointF& b);

// The smooth path from `a` to `b` through the route, leaving and entering horizontally.
QPainterPath bundledPath(const QPointF& a, const QPointF& b, const BundleRoute& route);

}  // namespace skygraph::app
