// A teaching view of Maze2D: the plane with its walls, wind, start and goal, and on top what the
// agent has learned so far (value heat map, greedy actions, basis functions, DCOB targets) and
// what it is doing (this episode's trajectory). It paints a MazeSnapshot and nothing else, so it
// can be fed from a live run, a recording, or a test.
#pragma once

#include <QImage>
#include <QWidget>
#include <optional>
#include <utility>
#include <vector>

#include "app/maze/maze_snapshot.h"

namespace skygraph::app {

class MazeView : public QWidget {
  Q_OBJECT

 public:
  // The layers a teacher can switch on and off, in the legend's order.
  enum class Layer { Arrows, Wind, Bfs, Targets, Path, HeatMap, Model };
  Q_ENUM(Layer)
  static constexpr int kLayerCount = 7;

  // How V(x) maps to colors. Growing: the range of this run so far, so that a color keeps its
  // meaning while the agent learns (it only widens; resetValueRange() starts it anew). Fixed: the
  // range given to setValueRange(). PerSnapshot: each snapshot's own min and max.
  enum class ValueScale { Growing, Fixed, PerSnapshot };
  Q_ENUM(ValueScale)

  explicit MazeView(QWidget* parent = nullptr);

  void setSnapshot(const MazeSnapshot& snapshot);
  const MazeSnapshot& snapshot() const { return snapshot_; }
  // Back to "no maze": the placeholder, no hover readout, and the growing range forgotten.
  void clear();
  // What an invalid snapshot shows instead of a maze; one or more lines, centred.
  void setPlaceholder(const QString& text);
  QString placeholder() const { return placeholder_; }

  void setShowHeatMap(bool on);
  bool showHeatMap() const { return show_heat_map_; }
  void setShowBfs(bool on);
  bool showBfs() const { return show_bfs_; }
  void setShowTargets(bool on);
  bool showTargets() const { return show_targets_; }
  void setShowArrows(bool on);
  bool showArrows() const { return show_arrows_; }
  void setShowWind(bool on);
  bool showWind() const { return show_wind_; }
  void setShowTrajectory(bool on);
  bool showTrajectory() const { return show_trajectory_; }
  // The dynamics model's arrows (chapter 5): where it predicts action `modelAction()` takes each
  // BF center. The action is an index among the learner's; out-of-range ones draw nothing.
  void setShowModel(bool on);
  bool showModel() const { return show_model_; }
  void setModelAction(int action);
  int modelAction() const { return model_action_; }
  // Bilinear blending of the heat map cells; off shows the cells as they are.
  void setSmoothHeatMap(bool on);
  bool smoothHeatMap() const { return smooth_heat_map_; }
  void setLayerShown(Layer layer, bool on);
  bool layerShown(Layer layer) const;
  // Whether the snapshot has anything to draw for the layer; the legend greys it out if not.
  bool layerAvailable(Layer layer) const;

  // Pins the color scale to [min, max] (ValueScale::Fixed), so that runs can be compared.
  void setValueRange(double min, double max);
  // Back to the default, growing scale, starting from the current snapshot.
  void clearValueRange();
  // Forgets the range grown so far; for the start of a new run. A fixed range stays.
  void resetValueRange();
  void setValueScale(ValueScale scale);
  ValueScale valueScale() const { return value_scale_; }
  // The range the colors span now; NaNs when there is nothing to color.
  std::pair<double, double> displayedValueRange() const { return valueRange(); }

  // False until V(x) varies over the plane: before that there are no arrows and no heat map.
  bool learned() const { return learned_; }

  // Multiplies every text, the legend and the arrow heads, for a projector.
  void setFontScale(double scale);
  double fontScale() const { return font_scale_; }

  // The caption's text and the hover readout's (empty when the cursor is off the plane).
  QString captionText() const;
  QString readoutText() const { return readout_; }

  // A square image of the view, fonts scaled to its size.
  QImage toImage(int size) const;
  bool exportPng(const QString& path, int size);

  // Where the plane and a legend entry land when the view is painted on a canvas of this size
  // (the widget's own size, or an exported image's); for hit testing.
  QRectF planeRect(const QSize& canvas) const;
  QRectF legendRect(Layer layer, const QSize& canvas) const;
  QRectF readoutRect(const QSize& canvas) const;

  QSize sizeHint() const override { return {520, 540}; }
  QSize minimumSizeHint() const override { return {200, 180}; }

 signals:
  void togglesChanged();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void contextMenuEvent(QContextMenuEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  struct LegendEntry {
    Layer layer = Layer::Arrows;
    QString label;
    QRectF rect;
  };
  struct Layout {
    QRectF plane;
    QRectF color_bar;  // empty when no heat map is drawn
    QRectF caption;
    QRectF readout;
    std::vector<LegendEntry> legend;
    bool legend_labels = true;  // false: check boxes and glyphs only, the names in tooltips
    double font_px = 12.0;
  };

  Layout layoutFor(const QSizeF& canvas) const;
  bool heatMapDrawn() const;
  bool arrowsDrawn() const;
  void paint(QPainter& p, const QSizeF& canvas, bool widget) const;
  void paintPlaceholder(QPainter& p, const QSizeF& canvas, double font_px) const;
  void paintHeatMap(QPainter& p, const QRectF& plane) const;
  void paintWind(QPainter& p, const QRectF& plane, const QColor& ink) const;
  void paintBfs(QPainter& p, const QRectF& plane, const QColor& ink) const;
  void paintWalls(QPainter& p, const QRectF& plane) const;
  void paintStartGoal(QPainter& p, const QRectF& plane, double font_px) const;
  void paintArrows(QPainter& p, const QRectF& plane) const;
  void paintTargets(QPainter& p, const QRectF& plane) const;
  void paintModel(QPainter& p, const QRectF& plane) const;
  QString modelActionLabel() const;
  void paintTrajectory(QPainter& p, const QRectF& plane) const;
  void paintFrame(QPainter& p, const Layout& l) const;
  void paintColorBar(QPainter& p, const Layout& l) const;
  void paintCaption(QPainter& p, const Layout& l) const;
  void paintReadout(QPainter& p, const Layout& l, bool widget) const;
  void paintLegend(QPainter& p, const Layout& l) const;
  void paintLegendGlyph(QPainter& p, Layer layer, const QRectF& box, double font_px) const;
  QPointF toCanvas(const QRectF& plane, double x, double y) const;
  double toCanvasLength(const QRectF& plane, double length) const;
  double basePixelSize(const QSizeF& canvas) const;
  std::pair<double, double> valueRange() const;
  std::pair<double, double> snapshotRange() const;
  void rebuildHeatImage();
  void updateHover(const QPointF& pos, const QPoint& global);
  QString readoutAt(double x, double y) const;
  std::optional<LegendEntry> legendEntryAt(const QPointF& pos) const;

  MazeSnapshot snapshot_;
  QImage heat_image_;
  QString placeholder_;
  bool show_heat_map_ = true;
  bool show_bfs_ = true;
  bool show_targets_ = true;
  bool show_arrows_ = true;
  bool show_wind_ = true;
  bool show_trajectory_ = true;
  bool show_model_ = true;
  int model_action_ = 0;
  bool smooth_heat_map_ = true;
  bool learned_ = false;
  ValueScale value_scale_ = ValueScale::Growing;
  double range_min_ = 0.0;  // the fixed range
  double range_max_ = 1.0;
  bool grown_ = false;  // the growing range has seen a learned snapshot
  double grown_min_ = 0.0;
  double grown_max_ = 0.0;
  double font_scale_ = 1.0;
  std::optional<QPointF> hover_;  // task coordinates under the cursor, on the plane only
  QString readout_;
};

}  // namespace skygraph::app
