#include "app/canvas/callout_item.h"

#include <QFontMetricsF>
#include <QPainter>
#include <QTimer>

namespace skygraph::app {
namespace {

constexpr qreal kMaxTextWidth = 300;
constexpr qreal kPad = 8;
constexpr qreal kPointer = 10;

QFont calloutFont() {
  QFont f;
  f.setPointSizeF(8.5);
  return f;
}

}  // namespace

CalloutItem::CalloutItem(const QString& text, const QPointF& anchor, bool to_left, int msecs)
    : text_(text), to_left_(to_left) {
  setPos(anchor);
  setZValue(100);
  // Readable at any zoom: the message matters more than its place being exact.
  setFlag(ItemIgnoresTransformations);
  // Clicks go through to the canvas: the callout must not get in the way of the next try.
  setAcceptedMouseButtons(Qt::NoButton);
  const QRectF text_rect =
      QFontMetricsF(calloutFont())
          .boundingRect(QRectF(0, 0, kMaxTextWidth, 1000), Qt::TextWordWrap | Qt::AlignLeft, text_);
  const QSizeF size(text_rect.width() + 2 * kPad, text_rect.height() + 2 * kPad);
  box_ = QRectF(QPointF(to_left ? -kPointer - size.width() : kPointer, -kPointer - size.height()),
                size);
  QTimer::singleShot(msecs, this, &QObject::deleteLater);
}

QRectF CalloutItem::boundingRect() const {
  return box_.united(QRectF(-1, -1, 2, 2)).adjusted(-2, -2, 2, 2);
}

void CalloutItem::paint(QPainter* painter, const QStyleOptionGraphicsItem*, QWidget*) {
  painter->setRenderHint(QPainter::Antialiasing);
  QPainterPath bubble;
  bubble.addRoundedRect(box_, 5, 5);
  QPainterPath pointer;
  pointer.moveTo(0, 0);
  const qreal near = to_left_ ? box_.right() - 6 : box_.left() + 6;
  const qreal far = to_left_ ? box_.right() - 22 : box_.left() + 22;
  pointer.lineTo(near, box_.bottom() - 1);
  pointer.lineTo(far, box_.bottom() - 1);
  pointer.closeSubpath();
  painter->setPen(QPen(QColor(200, 60, 50), 1.2));
  painter->setBrush(QColor(255, 244, 240));
  painter->drawPath(bubble.united(pointer));
  painter->setFont(calloutFont());
  painter->setPen(QColor(60, 20, 15));
  painter->drawText(box_.adjusted(kPad, kPad, -kPad, -kPad), Qt::TextWordWrap | Qt::AlignLeft,
                    text_);
}

}  // namespace skygraph::app
