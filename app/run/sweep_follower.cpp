#include "app/run/sweep_follower.h"

#include "app/plots/learning_curve.h"
#include "engine/file/input_file.h"

namespace skygraph::app {

SweepFollower::SweepFollower(const QString& dir, Sweep sweep, LearningCurvePlot* plot,
                             QObject* parent)
    : QObject(parent), dir_(dir.toStdString()), sweep_(std::move(sweep)), plot_(plot) {
  for (const SweepCondition& c : sweep_.conditions)
    for (std::uint64_t seed : sweep_.seeds)
      runs_.push_back({QString("%1 seed %2").arg(QString::fromStdString(c.id)).arg(seed),
                       QString::fromStdString(c.id), EpisodesCsvTail(runPath(dir_, c, seed))});
  timer_.setInterval(kIntervalMs);
  connect(&timer_, &QTimer::timeout, this, &SweepFollower::poll);
  timer_.start();
  poll();
}

long SweepFollower::episodesPlanned() const {
  return static_cast<long>(runs_.size()) * sweep_.episodes;
}

int SweepFollower::runsBegun() const {
  int n = 0;
  for (const Run& r : runs_) n += r.plot_run >= 0 && plot_->pointCount(r.plot_run) > 0;
  return n;
}

bool SweepFollower::sweepFinished() const {
  std::string text;
  if (!readInputFile(dir_ / "status.json", kMaxInputFileBytes, text).empty()) return false;
  const Json status = Json::parse(text, nullptr, false);
  return status.is_object() && status.value("finished", false);
}

void SweepFollower::poll() {
  // Read before reading the rows: a sweep that says it finished has written all it will.
  const bool done = sweepFinished();
  bool grew = false;
  bool complete = true;
  for (Run& r : runs_) {
    std::vector<EpisodeRow> rows;
    bool restarted = false;
    if (const std::string e = r.tail.read(rows, restarted); !e.empty())
      last_error_ = QString::fromStdString(e);
    if (restarted && r.plot_run >= 0) {
      episodes_read_ -= plot_->pointCount(r.plot_run);
      plot_->clearRun(r.plot_run);
    }
    if (!rows.empty()) {
      if (r.plot_run < 0) r.plot_run = plot_->addRun(r.name, r.group);
      for (const EpisodeRow& row : rows)
        plot_->appendEpisode(r.plot_run, row.episode, row.steps, row.wall_time, row.ret);
      episodes_read_ += static_cast<long>(rows.size());
      grew = true;
    }
    complete &= r.tail.rowsRead() >= sweep_.episodes;
  }
  if (grew) Q_EMIT progressed();
  if (done || complete) {
    timer_.stop();
    Q_EMIT finished();
  }
}

}  // namespace skygraph::app
