// The canvas's window onto a GraphScene: zoom about the mouse, pan with the middle button or
// space+drag, a light grid, a minimap when the graph does not fit, and the quick-add palette.
#pragma once

#include <QGraphicsView>
#include <QPointer>
#include <vector>

#include "app/canvas/palette.h"

namespace skygraph::app {

class GraphScene;
class Minimap;

class GraphView : public QGraphicsView {
  Q_OBJECT

 public:
  explicit GraphView(GraphScene* scene, QWidget* parent = nullptr);

  GraphScene* graphScene() const { return scene_; }
  qreal zoom() const { return transform().m11(); }
  Minimap* minimap() const { return minimap_; }
  // The quick-add palette while it is open.
  Palette* quickAdd() const { return quick_add_; }
  // Composites the quick-add palette offers besides the registry's types.
  void setComposites(const std::vector<Palette::Composite>& composites);

  static constexpr qreal kMinZoom = 0.1;
  static constexpr qreal kMaxZoom = 4.0;

 public slots:
  void fitAll();
  void zoomIn();
  void zoomOut();
  void resetZoom();
  // Scales to `zoom` keeping the scene point under `view_pos` where it is.
  void setZoom(qreal zoom, const QPoint& view_pos);
  void openQuickAdd(const QPointF& scene_pos, const QPoint& screen_pos);
  // For the docked palette: a new node in the middle of what the view shows.
  QString addNodeAtCenter(const QString& type);

 protected:
  bool event(QEvent* event) override;
  void drawBackground(QPainter* painter, const QRectF& rect) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void keyReleaseEvent(QKeyEvent* event) override;
  void focusOutEvent(QFocusEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void scrollContentsBy(int dx, int dy) override;

 private:
  void updateSceneRect();
  void updateMinimap();
  void updateCursor();

  GraphScene* scene_;
  Minimap* minimap_;
  QPointer<Palette> quick_add_;
  std::vector<Palette::Composite> composites_;
  bool space_held_ = false;
  bool panning_ = false;
  QPoint pan_last_;
};

}  // namespace skygraph::app
