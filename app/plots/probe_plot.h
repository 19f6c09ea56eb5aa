// A scrolling time plot of the values a user probes from the canvas (a port, a node's output):
// several named series against time, the newest window of data in view. Plain data in, no
// engine types.
#pragma once

#include <QString>
#include <QTimer>
#include <QWidget>
#include <vector>

class QCustomPlot;
class QCPGraph;
class QComboBox;
class QToolButton;

namespace skygraph::app {

class ProbePlot : public QWidget {
  Q_OBJECT

 public:
  explicit ProbePlot(QWidget* parent = nullptr);
  ~ProbePlot() override;

  void clear();
  int addSeries(const QString& name);
  int seriesCount() const { return static_cast<int>(graphs_.size()); }
  // -1 when there is none of that name.
  int findSeries(const QString& name) const;
  void append(int series, double t, double value);

  // Span of time in view; 0 shows everything kept.
  void setTimeWindow(double seconds);
  double timeWindow() const { return window_; }
  // Data older than this behind the newest sample is dropped, so a long session stays bounded.
  void setHistory(double seconds);
  double history() const { return history_; }
  // Scrolling with the newest data. Turned off when the user pans or zooms.
  void setFollow(bool on);
  bool follow() const { return follow_; }
  void setTimeLabel(const QString& label);
  void setYLabel(const QString& label);
  void setToolbarVisible(bool visible);

  void flush();
  bool exportPng(const QString& path, int width, int height);

  QCustomPlot* customPlot() const { return plot_; }
  QCPGraph* graph(int series) const;

 protected:
  void changeEvent(QEvent* event) override;

 private:
  void scheduleReplot();
  void updateRanges();

  QCustomPlot* plot_ = nullptr;
  QWidget* toolbar_ = nullptr;
  QComboBox* window_box_ = nullptr;
  QToolButton* follow_button_ = nullptr;
  std::vector<QCPGraph*> graphs_;
  double window_ = 10.0;
  double history_ = 600.0;
  double latest_t_ = 0.0;
  bool has_data_ = false;
  bool follow_ = true;
  QTimer replot_timer_;
  bool pending_ = false;
};

}  // namespace skygraph::app
