// A short message shown on the canvas where it concerns, e.g. why a link was refused, right at
// the port the user let go on; it goes away by itself, so it never needs dismissing.
#pragma once

#include <QGraphicsObject>
#include <QString>

namespace skygraph::app {

class CalloutItem : public QGraphicsObject {
  Q_OBJECT

 public:
  enum { Type = UserType + 4 };

  // `anchor` is the scene point the callout points at, the bubble to its upper left or upper
  // right (away from the node, to leave it readable); it deletes itself after `msecs`.
  CalloutItem(const QString& text, const QPointF& anchor, bool to_left, int msecs = 3000);

  int type() const override { return Type; }
  QRectF boundingRect() const override;
  void paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget* widget) override;

  const QString& text() const { return text_; }

 private:
  QString text_;
  QRectF box_;  // the text's box, relative to the anchor at (0, 0)
  bool to_left_;
};

}  // namespace skygraph::app
