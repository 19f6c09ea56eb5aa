// Follows a sweep directory into the learning curve: every run of the sweep is a run of the
// plot, grouped by condition, and while the sweep goes its curves grow. Twice a second it looks
// at each run's episodes.csv and parses only what was appended; it stops when DIR/status.json
// says the sweep finished (or every run has all its episodes).
#pragma once

#include <QObject>
#include <QString>
#include <QTimer>
#include <filesystem>
#include <vector>

#include "engine/run/episodes_csv.h"
#include "engine/sweep/sweep_file.h"

namespace skygraph::app {

class LearningCurvePlot;

class SweepFollower : public QObject {
  Q_OBJECT

 public:
  static constexpr int kIntervalMs = 500;

  // Reads what is there now; follows on when the sweep has not finished.
  SweepFollower(const QString& dir, Sweep sweep, LearningCurvePlot* plot,
                QObject* parent = nullptr);

  bool following() const { return timer_.isActive(); }
  void stop() { timer_.stop(); }
  long episodesRead() const { return episodes_read_; }
  long episodesPlanned() const;
  int runsBegun() const;
  // The last bad row met (named by file and line), or empty.
  const QString& lastError() const { return last_error_; }
  const Sweep& sweep() const { return sweep_; }

 signals:
  void progressed();  // new episodes were plotted
  void finished();    // following stopped: the sweep is done

 private:
  struct Run {
    QString name, group;
    EpisodesCsvTail tail;
    int plot_run = -1;  // added to the plot with its first rows
  };
  void poll();
  bool sweepFinished() const;

  std::filesystem::path dir_;
  Sweep sweep_;
  LearningCurvePlot* plot_;
  std::vector<Run> runs_;
  QTimer timer_;
  long episodes_read_ = 0;
  QString last_error_;
};

}  // namespace skygraph::app
