// Learning curves of one or several runs: per-episode values (typically the return) drawn faint,
// with TensorBoard's debiased moving average on top, or several seeds of one graph drawn as their
// mean with a shaded spread. Knows nothing of the engine; the caller feeds plain numbers.
//
// Built for live runs: appendEpisode() only appends to the plot's data and schedules a redraw;
// redraws are coalesced to at most ~20 per second, so thousands of episodes per second are fine.
#pragma once

#include <QString>
#include <QTimer>
#include <QWidget>
#include <vector>

#include "app/plots/smoothing.h"

class QCustomPlot;
class QCPGraph;
class QCPTextElement;
class QComboBox;
class QLabel;
class QMenu;
class QSlider;
class QToolButton;

namespace skygraph::app {

class LearningCurvePlot : public QWidget {
  Q_OBJECT

 public:
  enum class XAxis { Episodes, ControlSteps, WallTime };
  Q_ENUM(XAxis)
  // How runs of one group are drawn: each on its own, or as mean +- std / +- standard error.
  enum class Aggregate { None, MeanStd, MeanStderr };
  Q_ENUM(Aggregate)

  explicit LearningCurvePlot(QWidget* parent = nullptr);
  ~LearningCurvePlot() override;

  void clear();
  // Runs sharing a group are seeds of one graph and are averaged by the aggregate modes. The
  // group defaults to the name, so adding three runs called "dcob" groups them.
  int addRun(const QString& name, const QString& group = QString());
  int runCount() const { return static_cast<int>(runs_.size()); }
  QString runName(int run) const;
  int findRun(const QString& name) const;  // -1 when none
  int pointCount(int run) const;
  void renameRun(int run, const QString& name);
  void appendEpisode(int run, double episode, double control_steps, double wall_time, double value);
  // Drops a run's episodes (its file was cut back), keeping the run and its place.
  void clearRun(int run);

  void setXAxis(XAxis mode);
  XAxis xAxis() const { return x_axis_; }
  // TensorBoard's smoothing weight, clamped to [0, 0.999]. 0 shows the raw values only.
  void setSmoothing(double weight);
  double smoothing() const { return smoothing_; }
  void setAggregate(Aggregate mode);
  Aggregate aggregate() const { return aggregate_; }
  // Non-positive values have no place on a log axis and are simply not drawn there.
  void setLogY(bool on);
  bool logY() const { return log_y_; }
  void setShowRaw(bool on);
  bool showRaw() const { return show_raw_; }
  // Follow the data as it arrives. Turned off when the user pans or zooms, on by double click.
  void setAutoscale(bool on);
  bool autoscale() const { return autoscale_; }

  void setTitle(const QString& title);
  void setYLabel(const QString& label);
  // Overrides the x label that otherwise follows the x-axis mode; empty restores it.
  void setXLabel(const QString& label);
  void setToolbarVisible(bool visible);
  // Tick labels, axis labels, title and legend at `scale` times the widget's font (presentation).
  void setFontScale(double scale);

  // Draws whatever is pending now rather than at the next tick.
  void flush();

  bool exportPng(const QString& path, int width, int height);
  // Size 0 takes the widget's current size (800 x 500 when it has not been laid out).
  bool exportSvg(const QString& path, int width = 0, int height = 0);
  // One row per episode: run,episode,control_steps,wall_time,value,ema (ema at the current
  // smoothing weight).
  bool exportCsv(const QString& path) const;

  // For embedding and for tests; the graphs belong to the plot.
  QCustomPlot* customPlot() const { return plot_; }
  QCPGraph* rawGraph(int run) const;
  QCPGraph* smoothedGraph(int run) const;
  QCPGraph* meanGraph(int run) const;  // the aggregate line of the run's group

 signals:
  // A setting changed through the toolbar or a setter, so a host can persist it.
  void settingsChanged();

 protected:
  void changeEvent(QEvent* event) override;

 private:
  struct Point {
    double episode, control_steps, wall_time, value;
  };
  struct Run {
    QString name;
    int group = 0;
    int color = 0;
    std::vector<Point> points;
    std::vector<double> smoothed;
    DebiasedEma ema;
    QCPGraph* raw = nullptr;
    QCPGraph* smooth = nullptr;
  };
  struct Group {
    QString name;
    std::vector<int> runs;
    QCPGraph* raw_mean = nullptr;
    QCPGraph* mean = nullptr;
    QCPGraph* lower = nullptr;
    QCPGraph* upper = nullptr;
    bool dirty = false;
  };

  void buildToolbar();
  void syncToolbar();
  void showContextMenu(const QPoint& pos);
  void populateExportMenu(QMenu* menu);
  double xOf(const Point& p) const;
  QString defaultXLabel() const;
  void resmoothAll();
  void rebuildRunGraphs(Run& run);
  void rebuildGroup(Group& group);
  void updateVisibility();
  void updateLegendNames();
  void scheduleReplot();
  void onTick();
  void rescale();
  void applyXTicker();
  void applyTheme();

  QCustomPlot* plot_ = nullptr;
  QCPTextElement* title_ = nullptr;
  QWidget* toolbar_ = nullptr;
  QSlider* smoothing_slider_ = nullptr;
  QLabel* smoothing_label_ = nullptr;
  QComboBox* x_axis_box_ = nullptr;
  QComboBox* aggregate_box_ = nullptr;
  QToolButton* log_button_ = nullptr;

  std::vector<Run> runs_;
  std::vector<Group> groups_;
  XAxis x_axis_ = XAxis::Episodes;
  Aggregate aggregate_ = Aggregate::None;
  double smoothing_ = 0.6;
  bool log_y_ = false;
  bool show_raw_ = true;
  bool autoscale_ = true;
  QString x_label_override_;
  QTimer replot_timer_;
  bool pending_ = false;
  double font_scale_ = 1.0;
};

}  // namespace skygraph::app
