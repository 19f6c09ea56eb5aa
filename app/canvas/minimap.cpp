#include "app/canvas/minimap.h"

#include <QGraphicsScene>
#include <QGraphicsView>
#include <QMouseEvent>
#include <QPainter>
#include <algorithm>

namespace skygraph::app {
namespace {

constexpr qreal kInset = 4;

}  // namespace

Minimap::Minimap(QGraphicsView* view) : QWidget(view), view_(view) {
  setCursor(Qt::PointingHandCursor);
  setToolTip(tr("The whole graph; click or drag to move the view."));
}

QRectF Minimap::shownRect() const {
  if (!frozen_.isNull()) return frozen_;
  QRectF r = view_->mapToScene(view_->viewport()->rect()).boundingRect();
  if (view_->scene()) r = r.united(view_->scene()->itemsBoundingRect().adjusted(-20, -20, 20, 20));
  return r;
}

QRectF Minimap::mapRect() const {
  const QRectF area = QRectF(rect()).adjusted(kInset, kInset, -kInset, -kInset);
  const QRectF shown = shownRect();
  if (shown.isEmpty() || area.isEmpty()) return area;
  const qreal s = std::min(area.width() / shown.width(), area.height() / shown.height());
  QRectF r(0, 0, shown.width() * s, shown.height() * s);
  r.moveCenter(area.center());
  return r;
}

QPointF Minimap::toScene(const QPointF& p) const {
  const QRectF m = mapRect();
  const QRectF shown = shownRect();
  if (m.isEmpty()) return shown.center();
  return shown.topLeft() + QPointF((p.x() - m.left()) * shown.width() / m.width(),
                                   (p.y() - m.top()) * shown.height() / m.height());
}

QRectF Minimap::toMap(const QRectF& scene_rect) const {
  const QRectF m = mapRect();
  const QRectF shown = shownRect();
  if (shown.isEmpty()) return {};
  const qreal s = m.width() / shown.width();
  return QRectF(m.topLeft() + (scene_rect.topLeft() - shown.topLeft()) * s, scene_rect.size() * s);
}

void Minimap::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.setPen(QPen(QColor(150, 155, 165), 1));
  p.setBrush(QColor(255, 255, 255, 225));
  p.drawRoundedRect(QRectF(rect()).adjusted(0.5, 0.5, -0.5, -0.5), 4, 4);
  if (!view_->scene()) return;
  const QRectF target = mapRect();
  p.setClipRect(target.adjusted(-1, -1, 1, 1));
  view_->scene()->render(&p, target, shownRect(), Qt::IgnoreAspectRatio);
  const QRectF visible = toMap(view_->mapToScene(view_->viewport()->rect()).boundingRect());
  p.setPen(QPen(QColor(45, 125, 245), 1.5));
  p.setBrush(QColor(45, 125, 245, 30));
  p.drawRect(visible.intersected(target.adjusted(-1, -1, 1, 1)));
}

void Minimap::centerViewAt(const QPointF& minimap_pos) {
  view_->centerOn(toScene(minimap_pos));
  update();
}

void Minimap::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return;
  frozen_ = shownRect();
  centerViewAt(event->position());
}

void Minimap::mouseMoveEvent(QMouseEvent* event) {
  if (event->buttons() & Qt::LeftButton) centerViewAt(event->position());
}

void Minimap::mouseReleaseEvent(QMouseEvent*) {
  frozen_ = QRectF();
  update();
}

}  // namespace skygraph::app
