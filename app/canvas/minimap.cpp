#include "app/canvas/minimap.h"

#include <QGraphicsScene>
#include <QGraphicsView>
#include <QMouseEvent>
#include <QPainter>
#include <algorithm>

#include "app/canvas/graph_scene.h"
#include "app/canvas/node_item.h"

namespace skygraph::app {
namespace {
// Above this many nodes the map shows their boxes only.
constexpr int kSchematicAbove = 2000;

constexpr qreal kInset = 4;

}  // namespace

Minimap::Minimap(QGraphicsView* view) : QWidget(view), view_(view) {
  setCursor(Qt::PointingHandCursor);
  setToolTip(tr("The whole graph; click or drag to move the view."));
}

QRectF Minimap::shownRect() const {
  if (!frozen_.isNull()) return frozen_;
  QRectF r = view_->mapToScene(view_->viewport()->rect()).boundingRect();
  if (auto* graph = qobject_cast<const GraphScene*>(view_->scene()))
    r = r.united(graph->contentRect().adjusted(-20, -20, 20, 20));
  else if (view_->scene())
    r = r.united(view_->scene()->itemsBoundingRect().adjusted(-20, -20, 20, 20));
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
  p.drawPixmap(target.topLeft(), picture(target));
  const QRectF visible = toMap(view_->mapToScene(view_->viewport()->rect()).boundingRect());
  p.setPen(QPen(QColor(45, 125, 245), 1.5));
  p.setBrush(QColor(45, 125, 245, 30));
  p.drawRect(visible.intersected(target.adjusted(-1, -1, 1, 1)));
}

const QPixmap& Minimap::picture(const QRectF& target) {
  QGraphicsScene* scene = view_->scene();
  if (scene != watched_) {
    if (watched_) disconnect(watched_, nullptr, this, nullptr);
    watched_ = scene;
    connect(scene, &QGraphicsScene::changed, this, [this] { picture_stale_ = true; });
    picture_stale_ = true;
  }
  const QRectF shown = shownRect();
  const qreal dpr = devicePixelRatioF();
  const QSize size = (target.size() * dpr).toSize();
  if (!picture_stale_ && shown == picture_shown_ && picture_.size() == size) return picture_;
  picture_ = QPixmap(size.expandedTo({1, 1}));
  picture_.setDevicePixelRatio(dpr);
  picture_.fill(Qt::transparent);
  QPainter p(&picture_);
  const QRectF area(QPointF(0, 0), target.size());
  const auto* graph = qobject_cast<const GraphScene*>(scene);
  if (graph && graph->nodeItems().size() > kSchematicAbove) {
    // Thousands of nodes drawn in full at this scale cost most of a second and show no more
    // than their boxes.
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(110, 125, 150));
    const qreal s = area.width() / shown.width();
    for (const NodeItem* n : graph->nodeItems()) {
      const QRectF r = n->sceneBoundingRect();
      p.drawRect(QRectF((r.topLeft() - shown.topLeft()) * s, r.size() * s));
    }
  } else {
    p.setRenderHint(QPainter::Antialiasing);
    scene->render(&p, area, shown, Qt::IgnoreAspectRatio);
  }
  picture_shown_ = shown;
  picture_stale_ = false;
  return picture_;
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
