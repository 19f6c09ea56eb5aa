#include "app/canvas/port_item.h"

#include <QStyleOptionGraphicsItem>

#include <QCursor>
#include <QFontMetricsF>
#include <QGraphicsSceneHoverEvent>
#include <QPainter>

#include "app/canvas/canvas_colors.h"
#include "app/canvas/link_item.h"
#include "app/canvas/node_item.h"

namespace skygraph::app {
namespace {

constexpr qreal kRadius = 5.0;
constexpr qreal kHitRadius = 9.0;  // larger than the mark: a port should be easy to hit
constexpr qreal kLabelGap = 10.0;
constexpr qreal kRowHeight = 20.0;

QString kindWord(PortKind k) {
  switch (k) {
    case PortKind::DataOut:
      return "out-port";
    case PortKind::DataIn:
      return "in-port";
    case PortKind::EventOut:
      return "signal";
    case PortKind::EventIn:
      return "slot";
  }
  return {};
}

QString toolTipFor(const PortItem::Info& info) {
  QString head = "<b>" + info.name.toHtmlEscaped() + "</b> &mdash; " + kindWord(info.kind);
  if (!info.type_name.isEmpty()) head += " of <i>" + info.type_name.toHtmlEscaped() + "</i>";
  if (info.kind == PortKind::DataIn) head += info.required ? " (required)" : " (optional)";
  QString text = head;
  if (!info.help.isEmpty()) text += "<br>" + info.help.toHtmlEscaped();
  if (info.kind == PortKind::EventIn && info.type_name == "trigger")
    text += "<br><small>Takes any signal.</small>";
  if (info.type_name.isEmpty()) text += "<br><small>The node's type is unknown.</small>";
  return text;
}

}  // namespace

QFont PortItem::labelFont() {
  QFont f;
  f.setPointSizeF(8.5);
  return f;
}

PortItem::PortItem(NodeItem* node, Info info)
    : QGraphicsItem(node), node_(node), info_(std::move(info)) {
  setAcceptHoverEvents(true);
  setToolTip(toolTipFor(info_));
  setCursor(Qt::CrossCursor);
}

QString PortItem::label() const {
  return node_->id() + "." + info_.name;
}

bool PortItem::isInput() const {
  return info_.kind == PortKind::DataIn || info_.kind == PortKind::EventIn;
}

bool PortItem::isEvent() const {
  return info_.kind == PortKind::EventIn || info_.kind == PortKind::EventOut;
}

QColor PortItem::color() const {
  return info_.type_name.isEmpty() ? QColor(150, 150, 150) : typeColor(info_.type_name);
}

qreal PortItem::textWidth(const QString& name) {
  return QFontMetricsF(labelFont()).horizontalAdvance(name);
}

void PortItem::setLabelWidth(qreal width) {
  prepareGeometryChange();
  label_width_ = width;
}

QRectF PortItem::boundingRect() const {
  const qreal m = kHitRadius + 2;
  QRectF r(-m, -m, 2 * m, 2 * m);
  const qreal w = kLabelGap + label_width_;
  return r.united(isInput() ? QRectF(0, -kRowHeight / 2, w, kRowHeight)
                            : QRectF(-w, -kRowHeight / 2, w, kRowHeight));
}

QPainterPath PortItem::shape() const {
  QPainterPath p;
  p.addEllipse(QPointF(0, 0), kHitRadius, kHitRadius);
  return p;
}

QPainterPath PortItem::markPath(qreal r) const {
  QPainterPath p;
  if (isEvent()) {
    r *= 1.3;  // a diamond of the circle's width looks smaller than the circle
    p.moveTo(0, -r);
    p.lineTo(r, 0);
    p.lineTo(0, r);
    p.lineTo(-r, 0);
    p.closeSubpath();
  } else {
    p.addEllipse(QPointF(0, 0), r, r);
  }
  return p;
}

void PortItem::paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget*) {
  // Below a readable size the node's card stands for its ports (NodeItem::paint).
  if (option && option->levelOfDetailFromTransform(painter->worldTransform()) < 0.25) return;
  painter->setRenderHint(QPainter::Antialiasing);
  const QColor c = color();

  if (drop_state_ != DropState::None) {
    QColor halo = drop_state_ == DropState::Hovered ? QColor(40, 160, 80) : c;
    halo.setAlpha(drop_state_ == DropState::Hovered ? 200 : 110);
    painter->setPen(QPen(halo, drop_state_ == DropState::Hovered ? 3.0 : 2.0));
    painter->setBrush(Qt::NoBrush);
    painter->drawPath(markPath(kRadius + 4));
  }

  const qreal r = hovered_ ? kRadius + 1.5 : kRadius;
  // Filled when linked, hollow when free: an unlinked required in-port stands out.
  painter->setPen(QPen(c.darker(130), 1.4));
  painter->setBrush(links_.empty() ? QBrush(Qt::white) : QBrush(c));
  painter->drawPath(markPath(r));
  if (links_.empty()) {
    painter->setPen(Qt::NoPen);
    painter->setBrush(c);
    painter->drawPath(markPath(r * 0.45));
  }

  painter->setFont(labelFont());
  const bool optional_in = info_.kind == PortKind::DataIn && !info_.required;
  painter->setPen(optional_in ? QColor(110, 110, 110) : QColor(40, 40, 40));
  const QRectF text =
      isInput() ? QRectF(kLabelGap, -kRowHeight / 2, label_width_, kRowHeight)
                : QRectF(-kLabelGap - label_width_, -kRowHeight / 2, label_width_, kRowHeight);
  painter->drawText(text, Qt::AlignVCenter | (isInput() ? Qt::AlignLeft : Qt::AlignRight),
                    info_.name);
}

void PortItem::attach(LinkItem* link) {
  links_.push_back(link);
  update();
}

void PortItem::detach(LinkItem* link) {
  std::erase(links_, link);
  update();
}

void PortItem::setDropState(DropState s) {
  if (s == drop_state_) return;
  drop_state_ = s;
  update();
}

void PortItem::hoverEnterEvent(QGraphicsSceneHoverEvent*) {
  hovered_ = true;
  update();
}

void PortItem::hoverLeaveEvent(QGraphicsSceneHoverEvent*) {
  hovered_ = false;
  update();
}

}  // namespace skygraph::app
