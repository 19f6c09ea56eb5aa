// The canvas's window onto a GraphScene: zoom about the mouse, pan with the middle button or
// space+drag, a light grid, a minimap when the graph does not fit (in a corner free of nodes),
// the quick-add palette, drops from the docked palette, context menus, and image export.
#pragma once

#include <QGraphicsView>
#include <QInputDialog>
#include <QList>
#include <QMenu>
#include <QPointer>
#include <vector>

#include "app/canvas/palette.h"

class QAction;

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

  // For the window's menus, each with its shortcut: auto-layout, align and distribute.
  QList<QAction*> arrangeActions() const;
  // Checkable view options: the minimap, event links shown, faded or hidden (exclusive), links
  // bundled, and presentation mode (presentation scale 1.5).
  QList<QAction*> viewActions() const;

  // The context menu last opened, while it is open (tests, screenshots).
  QMenu* contextMenu() const { return context_menu_; }
  // The menu the right button opens at `view_pos`: for a port, a link, a node or empty canvas.
  QMenu* buildContextMenu(const QPoint& view_pos);
  QInputDialog* renameDialog() const { return rename_dialog_; }

  bool isMinimapEnabled() const { return minimap_enabled_; }
  double presentationScale() const;

  // The scene's items and a margin, as exported.
  QRectF exportRect() const;
  // The whole graph as a PNG (or any raster format Qt writes) at `scale` pixels per scene unit,
  // or as SVG when the name ends in .svg. False if there is nothing to draw or it cannot write.
  bool exportImage(const QString& path, double scale = 2.0);

  // Text on the empty canvas, as drawn.
  static QString emptyHint();
  // Below this many pixels the smallest node text is too small to read from the back of a room.
  static constexpr double kMinLabelPixels = 10;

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
  // The quick-add palette offering only the types that can take a link from `port_label`;
  // the choice is added at `scene_pos` and linked.
  void openLinkedQuickAdd(const QString& port_label, const QPointF& scene_pos,
                          const QPoint& screen_pos);
  void setMinimapEnabled(bool on);
  // 1.0 when editing, 1.5 to present: fitAll zooms 1.5 times closer, never so far out that node
  // text is below kMinLabelPixels, and shows the start of the graph to pan from.
  void setPresentationScale(double scale);
  // Asks for a new id for the one selected node (F2, or the node's context menu).
  void renameSelected();
  // Asks for a file name and exports (File > Export Canvas Image...).
  void exportImageWithDialog();

 signals:
  // F1 or the context menu on a node of `type`: the window shows the type's help.
  void helpRequested(const QString& type);
  // The context menu on a composite node: the window opens its definition.
  void openCompositeRequested(const QString& id);

 protected:
  bool event(QEvent* event) override;
  void drawBackground(QPainter* painter, const QRectF& rect) override;
  void drawForeground(QPainter* painter, const QRectF& rect) override;
  void contextMenuEvent(QContextMenuEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dragMoveEvent(QDragMoveEvent* event) override;
  void dropEvent(QDropEvent* event) override;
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
  void createActions();
  QColor canvasColor() const;
  QString selectedSingleNode() const;
  void askRename(const QString& id, const QString& problem);

  GraphScene* scene_;
  Minimap* minimap_;
  QPointer<Palette> quick_add_;
  QPointer<QMenu> context_menu_;
  QPointer<QInputDialog> rename_dialog_;
  QList<QAction*> arrange_actions_;
  QList<QAction*> view_actions_;
  QAction* minimap_action_ = nullptr;
  QAction* presentation_action_ = nullptr;
  bool minimap_enabled_ = true;
  double presentation_scale_ = 1.0;
  std::vector<Palette::Composite> composites_;
  bool space_held_ = false;
  bool panning_ = false;
  QPoint pan_last_;
};

}  // namespace skygraph::app
