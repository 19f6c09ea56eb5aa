// The whole scene in small, in a corner of the view, with a frame for the part the view shows;
// a click or a drag in it moves the view there. The view shows it only when the graph does not
// fit.
#pragma once

#include <QPixmap>
#include <QPointer>
#include <QRectF>
#include <QWidget>

class QGraphicsScene;
class QGraphicsView;

namespace skygraph::app {

class Minimap : public QWidget {
  Q_OBJECT

 public:
  explicit Minimap(QGraphicsView* view);

  // The part of the scene drawn: every item and the visible area.
  QRectF shownRect() const;
  // Where a point of the minimap is in the scene, and back.
  QPointF toScene(const QPointF& p) const;
  QRectF toMap(const QRectF& scene_rect) const;

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  QRectF mapRect() const;  // where shownRect() lands in the widget
  void centerViewAt(const QPointF& minimap_pos);

  // The scene in small, drawn again only when the scene or the part shown changed: scrolling
  // the view only moves the frame over it.
  const QPixmap& picture(const QRectF& target);

  QGraphicsView* view_;
  QPointer<QGraphicsScene> watched_;
  QPixmap picture_;
  QRectF picture_shown_;
  bool picture_stale_ = true;
  // Held while dragging: otherwise the map rescales under the mouse as the view moves.
  QRectF frozen_;
};

}  // namespace skygraph::app
