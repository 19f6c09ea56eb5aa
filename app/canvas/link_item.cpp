#include "app/canvas/link_item.h"

#include "app/canvas/graph_scene.h"

#include <QPainter>
#include <QStyleOptionGraphicsItem>
#include <QGraphicsScene>
#include <QPainterPathStroker>
#include <algorithm>
#include <cmath>

#include "app/canvas/node_item.h"
#include "app/canvas/port_item.h"

namespace skygraph::app {
namespace {

constexpr qreal kClearance = 14;  // between a detour and the nodes it avoids
constexpr int kSamples = 48;
constexpr int kMaxDetourTries = 4;
constexpr qreal kClimb = 40;  // from a bundle's hub up or down to its lane

}  // namespace

LinkItem::LinkItem(const DocLink& link, PortItem* from, PortItem* to)
    : link_(link), from_(from), to_(to) {
  setFlag(ItemIsSelectable);
  setZValue(-1);  // under the nodes, so that a link never hides a port
  setPen(linkPen(from_->color(), from_->isEvent()));
  refreshToolTip();
  from_->attach(this);
  to_->attach(this);
  updatePath();
}

LinkItem::~LinkItem() {
  from_->detach(this);
  to_->detach(this);
}

void LinkItem::setLink(const DocLink& link) {
  link_ = link;
  refreshToolTip();
}

void LinkItem::refreshToolTip() {
  const QString type = from_->info().type_name.isEmpty() ? "?" : from_->info().type_name;
  setToolTip(link_.from.toHtmlEscaped() + " &rarr; " + link_.to.toHtmlEscaped() + "<br><i>" +
             type.toHtmlEscaped() + "</i>");
}

QPainterPath LinkItem::curve(const QPointF& a, const QPointF& b) {
  // The handles grow with the distance, so that the curve leaves and enters its ports
  // horizontally whatever the distance.
  const qreal dx = b.x() - a.x();
  const qreal reach = dx >= 0 ? std::max(40.0, dx * 0.5) : std::min(150.0, 50 - dx * 0.25);
  QPainterPath p(a);
  p.cubicTo(a + QPointF(reach, 0), b - QPointF(reach, 0), b);
  return p;
}

QPainterPath LinkItem::loopBelow(const QPointF& a, const QPointF& b, qreal below) {
  constexpr qreal kTurn = 45;
  QPainterPath p(a);
  p.cubicTo(a + QPointF(kTurn, 0), QPointF(a.x() + kTurn, below), QPointF(a.x(), below));
  p.lineTo(b.x(), below);
  p.cubicTo(QPointF(b.x() - kTurn, below), b - QPointF(kTurn, 0), b);
  return p;
}

QPen LinkItem::linkPen(const QColor& color, bool event) {
  QPen p(color, 2.2, Qt::SolidLine, Qt::RoundCap);
  if (event) p.setDashPattern({3.0, 2.2});
  return p;
}

QPainterPath LinkItem::detour(const QPointF& a, const QPointF& b, qreal lane) {
  const qreal k = std::clamp((b.x() - a.x()) / 5, 12.0, 45.0);
  QPainterPath p(a);
  p.cubicTo(a + QPointF(k, 0), QPointF(a.x() + k, lane), QPointF(a.x() + 2 * k, lane));
  p.lineTo(std::max(a.x() + 2 * k, b.x() - 2 * k), lane);
  p.cubicTo(QPointF(b.x() - k, lane), b - QPointF(k, 0), b);
  return p;
}

void LinkItem::setFaded(bool faded) {
  if (faded == faded_) return;
  faded_ = faded;
  update();
}

std::vector<QRectF> LinkItem::obstaclesOn(const QPainterPath& p) const {
  std::vector<QRectF> hits;
  auto* graph = qobject_cast<const GraphScene*>(scene());
  if (!graph || !graph->routesAroundNodes()) return hits;
  std::vector<QPointF> samples;
  for (int i = 1; i < kSamples; ++i) samples.push_back(p.pointAtPercent(double(i) / kSamples));
  // The nodes themselves, not scene()->items(): that one sorts every item in the rectangle
  // (ports and labels too) and took seconds to route 2,500 links among 1,000 nodes.
  const QRectF bound = p.controlPointRect();
  for (const NodeItem* item : graph->nodeItems()) {
    if (item == from_->node() || item == to_->node()) continue;
    const QRectF r = item->sceneBoundingRect();
    if (!r.intersects(bound)) continue;
    if (std::any_of(samples.begin(), samples.end(),
                    [&](const QPointF& s) { return r.contains(s); }))
      hits.push_back(r);
  }
  return hits;
}

void LinkItem::updatePath() {
  reroute();
  if (!bundle_) return;
  if (auto* graph = qobject_cast<GraphScene*>(scene())) graph->scheduleRebundle();
}

void LinkItem::setBundle(const std::optional<BundleRoute>& route) {
  if (route == bundle_) return;
  bundle_ = route;
  reroute();
}

void LinkItem::reroute() {
  const QPointF a = from_->anchor();
  const QPointF b = to_->anchor();
  // Until the scene bundles again after a move, the old hubs serve, while the link still runs
  // forwards far enough to use them.
  if (bundle_ && bundles(a, b)) {
    setPath(bundledCourse(a, b));
    return;
  }
  if (b.x() >= a.x() - 10) {
    setPath(ownCourse(a, b));
    return;
  }
  // A link that runs backwards would cross the nodes it joins and look like a link between
  // others; it goes round under both instead, each port's row at its own depth so that the
  // loops of one node do not merge, unless they are bundled: then the loops between two nodes
  // share one depth, a kind apart.
  const qreal bottom = std::max(from_->node()->sceneBoundingRect().bottom(),
                                to_->node()->sceneBoundingRect().bottom());
  auto* graph = qobject_cast<const GraphScene*>(scene());
  const qreal depth = graph && graph->bundlesLinks() ? (from_->isEvent() ? 8 : 0)
                                                     : from_->pos().y() * 0.2;
  setPath(loopBelow(a, b, bottom + 16 + depth));
}

QPainterPath LinkItem::ownCourse(const QPointF& a, const QPointF& b) const {
  QPainterPath p = curve(a, b);
  std::vector<QRectF> hits = obstaclesOn(p);
  if (hits.empty()) return p;
  // Over or under everything in the way, whichever is the shorter way round; a lane that
  // runs into further nodes takes them in and tries again.
  QRectF in_way;
  for (const QRectF& r : hits) in_way |= r;
  const qreal mid = (a.y() + b.y()) / 2;
  for (int i = 0; i < kMaxDetourTries; ++i) {
    p = detour(a, b, laneAround(in_way, mid));
    hits = obstaclesOn(p);
    if (hits.empty()) break;
    for (const QRectF& r : hits) in_way |= r;
  }
  return p;
}

QPainterPath LinkItem::bundledCourse(const QPointF& a, const QPointF& b) const {
  BundleRoute r = *bundle_;
  QPainterPath p = bundledPath(a, b, r);
  std::vector<QRectF> hits = obstaclesOn(p);
  if (hits.empty()) return p;
  // The trunk takes a lane over or under what is in the way, climbing to it right by the hubs
  // as a detour does, and as a detour takes in further nodes and tries again; the hubs stay, so
  // that the links of the bundle still meet there and, meeting the same nodes, share the lane.
  QRectF in_way;
  for (const QRectF& h : hits) in_way |= h;
  const qreal mid = (r.source_trunk.y() + r.target_trunk.y()) / 2;
  const qreal climb = std::min(kClimb, (r.target_hub.x() - r.source_hub.x()) / 3);
  for (int i = 0; i < kMaxDetourTries; ++i) {
    const qreal lane = laneAround(in_way, mid);
    r.source_trunk = QPointF(r.source_hub.x() + climb, lane);
    r.target_trunk = QPointF(r.target_hub.x() - climb, lane);
    p = bundledPath(a, b, r);
    hits = obstaclesOn(p);
    if (hits.empty()) break;
    for (const QRectF& h : hits) in_way |= h;
  }
  return p;
}

qreal LinkItem::laneAround(const QRectF& in_way, qreal mid) {
  const qreal above = in_way.top() - kClearance;
  const qreal below = in_way.bottom() + kClearance;
  return std::abs(mid - above) <= std::abs(below - mid) ? above : below;
}

QRectF LinkItem::boundingRect() const {
  // The curve lies within its control points; the margin is half the stroke shape() picks by.
  // Cheap: the scene asks for it far more often than for the shape.
  return path().controlPointRect().adjusted(-6, -6, 6, 6);
}

QPainterPath LinkItem::shape() const {
  QPainterPathStroker stroker;
  stroker.setWidth(10);  // a thin curve should still be easy to click
  return stroker.createStroke(path());
}

void LinkItem::paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget*) {
  // Thousands of links far out: hairlines without antialiasing, which paint many times faster.
  const bool far = option && option->levelOfDetailFromTransform(painter->worldTransform()) < 0.25;
  painter->setRenderHint(QPainter::Antialiasing, !far);
  if (faded_ && !isSelected()) painter->setOpacity(painter->opacity() * 0.22);
  painter->setBrush(Qt::NoBrush);
  if (isSelected()) {
    painter->setPen(QPen(QColor(45, 125, 245, 110), 7, Qt::SolidLine, Qt::RoundCap));
    painter->drawPath(path());
  }
  painter->setPen(pen());
  painter->drawPath(path());
}

}  // namespace skygraph::app
