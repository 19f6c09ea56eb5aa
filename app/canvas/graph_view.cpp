#include "app/canvas/graph_view.h"

#include <QKeyEvent>
#include <QScrollBar>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "app/canvas/graph_scene.h"
#include "app/canvas/minimap.h"
#include "app/canvas/node_item.h"

namespace skygraph::app {
namespace {

constexpr qreal kZoomStep = 1.25;
constexpr qreal kGrid = 20;
constexpr int kGridMajorEvery = 5;
const QSize kMinimapSize(200, 130);
constexpr int kMinimapMargin = 10;

}  // namespace

GraphView::GraphView(GraphScene* scene, QWidget* parent)
    : QGraphicsView(scene, parent), scene_(scene) {
  setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing |
                 QPainter::SmoothPixmapTransform);
  setDragMode(RubberBandDrag);
  setRubberBandSelectionMode(Qt::IntersectsItemShape);
  // Zoom and scroll are done by hand about the mouse; the anchors would fight that.
  setTransformationAnchor(NoAnchor);
  setResizeAnchor(AnchorViewCenter);
  setViewportUpdateMode(SmartViewportUpdate);
  setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setFrameShape(QFrame::NoFrame);
  setFocusPolicy(Qt::StrongFocus);

  minimap_ = new Minimap(this);
  minimap_->resize(kMinimapSize);
  minimap_->hide();

  connect(scene_, &QGraphicsScene::changed, this, [this] {
    updateSceneRect();
    updateMinimap();
  });
  connect(scene_, &GraphScene::quickAddRequested, this, &GraphView::openQuickAdd);
  updateSceneRect();
}

void GraphView::setComposites(const std::vector<Palette::Composite>& composites) {
  composites_ = composites;
}

void GraphView::updateSceneRect() {
  // Room to pan well past the graph on every side, and never less than what is on screen, so
  // that the view does not jump when the graph shrinks.
  const qreal margin = std::max(viewport()->width(), viewport()->height()) / zoom();
  QRectF r = scene_->itemsBoundingRect().adjusted(-margin, -margin, margin, margin);
  r = r.united(mapToScene(viewport()->rect()).boundingRect());
  if (r != sceneRect()) setSceneRect(r);
}

void GraphView::updateMinimap() {
  const QRectF items = scene_->itemsBoundingRect();
  const QRectF visible = mapToScene(viewport()->rect()).boundingRect();
  const bool show = !items.isEmpty() && !visible.contains(items);
  minimap_->move(width() - minimap_->width() - kMinimapMargin,
                 height() - minimap_->height() - kMinimapMargin);
  minimap_->setVisible(show);
  if (show) minimap_->update();
}

void GraphView::setZoom(qreal target, const QPoint& view_pos) {
  target = std::clamp(target, kMinZoom, kMaxZoom);
  const qreal factor = target / zoom();
  if (std::abs(factor - 1) < 1e-9) return;
  const QPointF anchor = mapToScene(view_pos);
  scale(factor, factor);
  updateSceneRect();
  const QPointF drift = mapFromScene(anchor) - QPointF(view_pos);
  horizontalScrollBar()->setValue(horizontalScrollBar()->value() + qRound(drift.x()));
  verticalScrollBar()->setValue(verticalScrollBar()->value() + qRound(drift.y()));
  updateMinimap();
}

void GraphView::zoomIn() {
  setZoom(zoom() * kZoomStep, viewport()->rect().center());
}
void GraphView::zoomOut() {
  setZoom(zoom() / kZoomStep, viewport()->rect().center());
}
void GraphView::resetZoom() {
  setZoom(1.0, viewport()->rect().center());
}

void GraphView::fitAll() {
  const QRectF items = scene_->itemsBoundingRect();
  if (items.isEmpty()) {
    resetZoom();
    return;
  }
  const QRectF target = items.adjusted(-40, -40, 40, 40);
  const qreal fit =
      std::min(viewport()->width() / target.width(), viewport()->height() / target.height());
  // A small graph is shown at its natural size, not blown up.
  setTransform(
      QTransform::fromScale(std::clamp(fit, kMinZoom, 1.0), std::clamp(fit, kMinZoom, 1.0)));
  updateSceneRect();
  centerOn(target.center());
  updateMinimap();
}

QString GraphView::addNodeAtCenter(const QString& type) {
  QPointF at = mapToScene(viewport()->rect().center()) - QPointF(75, 40);
  // Several adds in a row step down and right instead of stacking on one spot.
  auto taken = [this](const QPointF& p) {
    for (QGraphicsItem* i : scene_->items(QRectF(p, QSizeF(12, 12))))
      if (i->type() == NodeItem::Type && (i->pos() - p).manhattanLength() < 12) return true;
    return false;
  };
  for (int i = 0; i < 50 && taken(at); ++i) at += QPointF(30, 30);
  return scene_->addNode(type, at);
}

void GraphView::openQuickAdd(const QPointF& scene_pos, const QPoint& screen_pos) {
  if (quick_add_) quick_add_->close();
  quick_add_ = Palette::popup(scene_->document()->registry(), composites_, screen_pos, this);
  connect(quick_add_, &Palette::addRequested, this,
          [this, scene_pos](const QString& type) { scene_->addNode(type, scene_pos); });
}

bool GraphView::event(QEvent* event) {
  // Tab would move the keyboard focus away; on the canvas it opens the quick-add palette.
  if (event->type() == QEvent::KeyPress) {
    auto* key = static_cast<QKeyEvent*>(event);
    if (key->key() == Qt::Key_Tab && key->modifiers() == Qt::NoModifier && !scene_->focusItem()) {
      QPoint at = viewport()->mapFromGlobal(QCursor::pos());
      if (!viewport()->rect().contains(at)) at = viewport()->rect().center();
      openQuickAdd(mapToScene(at), viewport()->mapToGlobal(at));
      return true;
    }
  }
  return QGraphicsView::event(event);
}

void GraphView::drawBackground(QPainter* painter, const QRectF& rect) {
  // Follows the application's theme; the nodes stay light cards on either.
  const bool dark = palette().color(QPalette::Window).lightness() < 128;
  painter->fillRect(rect, dark ? QColor(38, 40, 44) : QColor(245, 246, 248));
  const qreal z = zoom();
  // Fine lines only where they are far enough apart to read as a grid, not a grey wash.
  const bool minor = kGrid * z >= 8;
  const qreal step = kGrid * kGridMajorEvery;
  QPen minor_pen(dark ? QColor(48, 50, 55) : QColor(232, 234, 238), 0);
  QPen major_pen(dark ? QColor(60, 63, 69) : QColor(218, 221, 227), 0);
  const qreal first_x = std::floor(rect.left() / kGrid) * kGrid;
  const qreal first_y = std::floor(rect.top() / kGrid) * kGrid;
  for (qreal x = first_x; x <= rect.right(); x += kGrid) {
    const bool major = std::fmod(std::abs(x), step) < 0.5;
    if (!major && !minor) continue;
    painter->setPen(major ? major_pen : minor_pen);
    painter->drawLine(QPointF(x, rect.top()), QPointF(x, rect.bottom()));
  }
  for (qreal y = first_y; y <= rect.bottom(); y += kGrid) {
    const bool major = std::fmod(std::abs(y), step) < 0.5;
    if (!major && !minor) continue;
    painter->setPen(major ? major_pen : minor_pen);
    painter->drawLine(QPointF(rect.left(), y), QPointF(rect.right(), y));
  }
}

void GraphView::wheelEvent(QWheelEvent* event) {
  const int delta = event->angleDelta().y();
  if (delta == 0) {
    QGraphicsView::wheelEvent(event);
    return;
  }
  // One notch (120) is one zoom step; touchpads send smaller deltas and zoom smoothly.
  setZoom(zoom() * std::pow(kZoomStep, delta / 120.0), event->position().toPoint());
  event->accept();
}

void GraphView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::MiddleButton || (event->button() == Qt::LeftButton && space_held_)) {
    panning_ = true;
    pan_last_ = event->position().toPoint();
    updateCursor();
    event->accept();
    return;
  }
  QGraphicsView::mousePressEvent(event);
}

void GraphView::mouseMoveEvent(QMouseEvent* event) {
  if (panning_) {
    const QPoint p = event->position().toPoint();
    const QPoint d = p - pan_last_;
    pan_last_ = p;
    horizontalScrollBar()->setValue(horizontalScrollBar()->value() - d.x());
    verticalScrollBar()->setValue(verticalScrollBar()->value() - d.y());
    event->accept();
    return;
  }
  QGraphicsView::mouseMoveEvent(event);
}

void GraphView::mouseReleaseEvent(QMouseEvent* event) {
  if (panning_ && (event->button() == Qt::MiddleButton || event->button() == Qt::LeftButton)) {
    panning_ = false;
    updateSceneRect();
    updateCursor();
    event->accept();
    return;
  }
  QGraphicsView::mouseReleaseEvent(event);
}

void GraphView::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_Space && !scene_->focusItem()) {
    if (!event->isAutoRepeat()) {
      space_held_ = true;
      updateCursor();
    }
    event->accept();
    return;
  }
  QGraphicsView::keyPressEvent(event);
}

void GraphView::keyReleaseEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_Space && !event->isAutoRepeat() && space_held_) {
    space_held_ = false;
    updateCursor();
    event->accept();
    return;
  }
  QGraphicsView::keyReleaseEvent(event);
}

void GraphView::focusOutEvent(QFocusEvent* event) {
  // The release of a space held while focus left would never arrive.
  space_held_ = false;
  panning_ = false;
  updateCursor();
  QGraphicsView::focusOutEvent(event);
}

void GraphView::updateCursor() {
  if (panning_)
    viewport()->setCursor(Qt::ClosedHandCursor);
  else if (space_held_)
    viewport()->setCursor(Qt::OpenHandCursor);
  else
    viewport()->unsetCursor();
}

void GraphView::resizeEvent(QResizeEvent* event) {
  QGraphicsView::resizeEvent(event);
  updateSceneRect();
  updateMinimap();
}

void GraphView::scrollContentsBy(int dx, int dy) {
  QGraphicsView::scrollContentsBy(dx, dy);
  updateMinimap();
}

}  // namespace skygraph::app
