// A link on the canvas: a cubic Bezier curve from an out-port or signal to an in-port or slot,
// colored by the value type it carries, dashed for events. A link that would run under other
// nodes detours above or below them, so that it never seems to enter a node it does not join;
// a bundled link runs along the trunk it shares with its neighbours instead (link_bundles.h).
#pragma once

#include <QGraphicsPathItem>
#include <optional>
#include <vector>

#include "app/canvas/link_bundles.h"
#include "app/document/graph_document.h"

namespace skygraph::app {

class PortItem;

class LinkItem : public QGraphicsPathItem {
 public:
  enum { Type = UserType + 3 };

  // Attaches itself to both ports, and detaches in its destructor.
  LinkItem(const DocLink& link, PortItem* from, PortItem* to);
  ~LinkItem() override;

  int type() const override { return Type; }
  QRectF boundingRect() const override;
  QPainterPath shape() const override;
  void paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget* widget) override;

  const DocLink& link() const { return link_; }
  void setLink(const DocLink& link);  // after a rename
  PortItem* from() const { return from_; }
  PortItem* to() const { return to_; }

  // Follows its ports; a bundled link also asks the scene to bundle anew, since a moved end
  // moves the hubs its neighbours share.
  void updatePath();
  // The bundle it runs along, or none for its own route; repaths only when the route changes.
  void setBundle(const std::optional<BundleRoute>& route);
  const std::optional<BundleRoute>& bundle() const { return bundle_; }
  // Its own route anew (detours around what is in the way), without asking for a new bundle.
  void reroute();
  // Drawn at a fraction of its opacity (events, when the user fades them to read the data flow).
  void setFaded(bool faded);
  bool isFaded() const { return faded_; }
  // The node rectangles, other than its own two, that the path runs through.
  std::vector<QRectF> obstaclesOn(const QPainterPath& path) const;

  // The curve between two points that leaves `a` to the right and enters `b` from the left;
  // the rubber band that follows the mouse is drawn with it.
  static QPainterPath curve(const QPointF& a, const QPointF& b);
  // From `a` round under everything down to `below`, into `b` from the left.
  static QPainterPath loopBelow(const QPointF& a, const QPointF& b, qreal below);
  static QPen linkPen(const QColor& color, bool event);
  // From `a` over to a horizontal lane at height `lane`, along it, and into `b`.
  static QPainterPath detour(const QPointF& a, const QPointF& b, qreal lane);

 private:
  void refreshToolTip();
  // Forwards: the curve, or a detour round the nodes in its way.
  QPainterPath ownCourse(const QPointF& a, const QPointF& b) const;
  // Forwards along its bundle, the trunk moved over or under the nodes in its way.
  QPainterPath bundledCourse(const QPointF& a, const QPointF& b) const;
  // The lane just over or just under `in_way`, whichever is nearer `mid`.
  static qreal laneAround(const QRectF& in_way, qreal mid);

  DocLink link_;
  PortItem* from_;
  PortItem* to_;
  bool faded_ = false;
  std::optional<BundleRoute> bundle_;
};

}  // namespace skygraph::app
