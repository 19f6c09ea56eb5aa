// A teaching view of Maze2D: the plane with its walls, wind, start and goal, and on top what the
// agent has learned so far (value heat map, greedy actions, basis functions, DCOB targets) and
// what it is doing (this episode's trajectory). It paints a MazeSnapshot and nothing else, so it
// can be fed from a live run, a recording, or a test.
#pragma once

#include <QImage>
#include <QWidget>

#include "app/maze/maze_snapshot.h"

namespace skygraph::app {

class MazeView : public QWidget {
  Q_OBJECT

 public:
  explicit MazeView(QWidget* parent = nullptr);

  void setSnapshot(const MazeSnapshot& snapshot);
  const MazeSnapshot& snapshot() const { return snapshot_; }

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
  // Bilinear blending of the heat map cells; off shows the cells as they are.
  void setSmoothHeatMap(bool on);
  bool smoothHeatMap() const { return smooth_heat_map_; }

  // Pins the color scale, so that snapshots taken during learning can be compared; by default
  // it spans each snapshot's own min and max.
  void setValueRange(double min, double max);
  void clearValueRange();

  // A square image of the view, fonts scaled to its size.
  QImage toImage(int size) const;
  bool exportPng(const QString& path, int size);

  // Where the plane lands when the view is painted on a canvas of this size (the widget's own
  // size, or an exported image's); for hit testing.
  QRectF planeRect(const QSize& canvas) const;

  QSize sizeHint() const override { return {520, 480}; }
  QSize minimumSizeHint() const override { return {200, 180}; }

 signals:
  void togglesChanged();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void contextMenuEvent(QContextMenuEvent* event) override;

 private:
  struct Layout {
    QRectF plane;
    QRectF color_bar;  // empty when no heat map is drawn
    QRectF caption;
    double font_px = 12.0;
  };

  Layout layoutFor(const QSizeF& canvas) const;
  bool heatMapDrawn() const;
  void paint(QPainter& p, const QSizeF& canvas) const;
  void paintHeatMap(QPainter& p, const QRectF& plane) const;
  void paintWind(QPainter& p, const QRectF& plane, const QColor& ink) const;
  void paintBfs(QPainter& p, const QRectF& plane, const QColor& ink) const;
  void paintWalls(QPainter& p, const QRectF& plane) const;
  void paintStartGoal(QPainter& p, const QRectF& plane, double font_px) const;
  void paintArrows(QPainter& p, const QRectF& plane) const;
  void paintTargets(QPainter& p, const QRectF& plane) const;
  void paintTrajectory(QPainter& p, const QRectF& plane) const;
  void paintFrame(QPainter& p, const Layout& l) const;
  void paintColorBar(QPainter& p, const Layout& l) const;
  void paintCaption(QPainter& p, const Layout& l) const;
  QPointF toCanvas(const QRectF& plane, double x, double y) const;
  double toCanvasLength(const QRectF& plane, double length) const;
  std::pair<double, double> valueRange() const;
  void rebuildHeatImage();

  MazeSnapshot snapshot_;
  QImage heat_image_;
  bool show_heat_map_ = true;
  bool show_bfs_ = true;
  bool show_targets_ = true;
  bool show_arrows_ = true;
  bool show_wind_ = true;
  bool show_trajectory_ = true;
  bool smooth_heat_map_ = true;
  bool fixed_range_ = false;
  double range_min_ = 0.0;
  double range_max_ = 1.0;
};

}  // namespace skygraph::app
