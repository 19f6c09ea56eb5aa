#include "app/canvas/link_item.h"

#include <QPainter>
#include <QPainterPathStroker>
#include <algorithm>
#include <cmath>

#include "app/canvas/node_item.h"
#include "app/canvas/port_item.h"

namespace skygraph::app {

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

void LinkItem::updatePath() {
  const QPointF a = from_->anchor();
  const QPointF b = to_->anchor();
  if (b.x() >= a.x() - 10) {
    setPath(curve(a, b));
    return;
  }
  // A link that runs backwards would cross the nodes it joins and look like a link between
  // others; it goes round under both instead, each port's row at its own depth so that the
  // loops of one node do not merge.
  const qreal bottom = std::max(from_->node()->sceneBoundingRect().bottom(),
                                to_->node()->sceneBoundingRect().bottom());
  setPath(loopBelow(a, b, bottom + 16 + from_->pos().y() * 0.2));
}

QRectF LinkItem::boundingRect() const {
  return shape().boundingRect();
}

QPainterPath LinkItem::shape() const {
  QPainterPathStroker stroker;
  stroker.setWidth(10);  // a thin curve should still be easy to click
  return stroker.createStroke(path());
}

void LinkItem::paint(QPainter* painter, const QStyleOptionGraphicsItem*, QWidget*) {
  painter->setRenderHint(QPainter::Antialiasing);
  painter->setBrush(Qt::NoBrush);
  if (isSelected()) {
    painter->setPen(QPen(QColor(45, 125, 245, 110), 7, Qt::SolidLine, Qt::RoundCap));
    painter->drawPath(path());
  }
  painter->setPen(pen());
  painter->drawPath(path());
}

}  // namespace skygraph::app
