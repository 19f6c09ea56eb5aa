#include "app/plots/learning_curve.h"

#include <qcustomplot.h>

#include <QComboBox>
#include <QFile>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenu>
#include <QSlider>
#include <QTextStream>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <limits>

#include "app/plots/plot_export.h"
#include "app/plots/plot_theme.h"
#include "app/plots/run_stats.h"

namespace skygraph::app {

namespace {

constexpr int kReplotIntervalMs = 50;
constexpr double kMaxSmoothing = 0.999;
constexpr int kSliderSteps = 100;

QString csvField(const QString& s) {
  if (!s.contains(QLatin1Char(',')) && !s.contains(QLatin1Char('"')) &&
      !s.contains(QLatin1Char('\n'))) {
    return s;
  }
  QString quoted = s;
  quoted.replace(QLatin1String("\""), QLatin1String("\"\""));
  return QLatin1Char('"') + quoted + QLatin1Char('"');
}

QString csvNumber(double v) { return QString::number(v, 'g', QLocale::FloatingPointShortest); }

QColor withAlpha(QColor c, int alpha) {
  c.setAlpha(alpha);
  return c;
}

// Ticks at whole numbers only, for axes that count (episodes, control steps): a curve of three
// episodes has no episode 0.5.
class IntegerTicker : public QCPAxisTicker {
 protected:
  double getTickStep(const QCPRange& range) override {
    return std::max(1.0, std::round(QCPAxisTicker::getTickStep(range)));
  }
  int getSubTickCount(double step) override {
    return step >= 5 ? QCPAxisTicker::getSubTickCount(step) : 0;
  }
};

}  // namespace

LearningCurvePlot::LearningCurvePlot(QWidget* parent) : QWidget(parent), plot_(new QCustomPlot(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  buildToolbar();
  layout->addWidget(toolbar_);
  layout->addWidget(plot_, 1);

  plot_->setAntialiasedElements(QCP::aePlottables | QCP::aeFills | QCP::aeItems | QCP::aeLegendItems);
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot_->setAutoAddPlottableToLegend(false);
  // Bands under the faint raw lines, both under the smoothed lines, whatever order runs arrive in.
  plot_->addLayer(QStringLiteral("raw"), plot_->layer(QStringLiteral("main")), QCustomPlot::limBelow);
  plot_->addLayer(QStringLiteral("band"), plot_->layer(QStringLiteral("raw")), QCustomPlot::limBelow);
  plot_->legend->setVisible(true);
  plot_->axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignBottom | Qt::AlignRight);
  plot_->yAxis->setLabel(tr("Return"));
  plot_->xAxis->setLabel(defaultXLabel());
  applyXTicker();
  plot_->setContextMenuPolicy(Qt::CustomContextMenu);

  connect(plot_, &QCustomPlot::customContextMenuRequested, this, &LearningCurvePlot::showContextMenu);
  connect(plot_, &QCustomPlot::mouseWheel, this, [this] { autoscale_ = false; });
  connect(plot_, &QCustomPlot::mouseMove, this, [this](QMouseEvent* e) {
    if (e->buttons() & Qt::LeftButton) autoscale_ = false;
  });
  connect(plot_, &QCustomPlot::mouseDoubleClick, this, [this] { setAutoscale(true); });

  replot_timer_.setSingleShot(true);
  replot_timer_.setInterval(kReplotIntervalMs);
  connect(&replot_timer_, &QTimer::timeout, this, &LearningCurvePlot::onTick);

  applyTheme();
  syncToolbar();
}

LearningCurvePlot::~LearningCurvePlot() = default;

void LearningCurvePlot::buildToolbar() {
  toolbar_ = new QWidget(this);
  auto* row = new QHBoxLayout(toolbar_);
  row->setContentsMargins(4, 2, 4, 2);
  row->setSpacing(6);

  row->addWidget(new QLabel(tr("Smoothing"), toolbar_));
  smoothing_slider_ = new QSlider(Qt::Horizontal, toolbar_);
  smoothing_slider_->setRange(0, kSliderSteps - 1);
  smoothing_slider_->setFixedWidth(120);
  smoothing_slider_->setToolTip(tr("Exponential moving average weight, debiased as in TensorBoard"));
  row->addWidget(smoothing_slider_);
  smoothing_label_ = new QLabel(toolbar_);
  smoothing_label_->setMinimumWidth(smoothing_label_->fontMetrics().horizontalAdvance(QStringLiteral("0.000")));
  row->addWidget(smoothing_label_);
  connect(smoothing_slider_, &QSlider::valueChanged, this,
          [this](int v) { setSmoothing(static_cast<double>(v) / kSliderSteps); });

  x_axis_box_ = new QComboBox(toolbar_);
  x_axis_box_->addItem(tr("Episodes"), QVariant::fromValue(XAxis::Episodes));
  x_axis_box_->addItem(tr("Control steps"), QVariant::fromValue(XAxis::ControlSteps));
  x_axis_box_->addItem(tr("Wall time"), QVariant::fromValue(XAxis::WallTime));
  x_axis_box_->setToolTip(tr("Quantity on the x axis"));
  row->addWidget(x_axis_box_);
  connect(x_axis_box_, &QComboBox::activated, this,
          [this](int i) { setXAxis(x_axis_box_->itemData(i).value<XAxis>()); });

  aggregate_box_ = new QComboBox(toolbar_);
  aggregate_box_->addItem(tr("Each run"), QVariant::fromValue(Aggregate::None));
  aggregate_box_->addItem(tr("Mean ± std"), QVariant::fromValue(Aggregate::MeanStd));
  aggregate_box_->addItem(tr("Mean ± s.e."), QVariant::fromValue(Aggregate::MeanStderr));
  aggregate_box_->setToolTip(tr("Draw runs of the same graph separately or as their mean"));
  row->addWidget(aggregate_box_);
  connect(aggregate_box_, &QComboBox::activated, this,
          [this](int i) { setAggregate(aggregate_box_->itemData(i).value<Aggregate>()); });

  log_button_ = new QToolButton(toolbar_);
  log_button_->setText(tr("Log y"));
  log_button_->setCheckable(true);
  log_button_->setToolTip(tr("Logarithmic y axis (values <= 0 are not drawn)"));
  row->addWidget(log_button_);
  connect(log_button_, &QToolButton::toggled, this, &LearningCurvePlot::setLogY);

  row->addStretch(1);

  auto* fit = new QToolButton(toolbar_);
  fit->setText(tr("Fit"));
  fit->setToolTip(tr("Fit the view to the data and follow new data (double click the plot)"));
  row->addWidget(fit);
  connect(fit, &QToolButton::clicked, this, [this] { setAutoscale(true); });

  auto* exportButton = new QToolButton(toolbar_);
  exportButton->setText(tr("Export"));
  exportButton->setPopupMode(QToolButton::InstantPopup);
  auto* menu = new QMenu(exportButton);
  populateExportMenu(menu);
  exportButton->setMenu(menu);
  row->addWidget(exportButton);
}

void LearningCurvePlot::populateExportMenu(QMenu* menu) {
  menu->addAction(tr("Export PNG…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Export PNG"), QString(), tr("PNG image (*.png)"));
    if (!path.isEmpty()) exportPng(path, plot_->width(), plot_->height());
  });
  menu->addAction(tr("Export SVG…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Export SVG"), QString(), tr("SVG image (*.svg)"));
    if (!path.isEmpty()) exportSvg(path);
  });
  menu->addAction(tr("Export CSV…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Export CSV"), QString(), tr("CSV table (*.csv)"));
    if (!path.isEmpty()) exportCsv(path);
  });
}

void LearningCurvePlot::showContextMenu(const QPoint& pos) {
  QMenu menu(this);
  menu.addAction(tr("Fit view"), this, [this] { setAutoscale(true); });
  QAction* raw = menu.addAction(tr("Show raw values"));
  raw->setCheckable(true);
  raw->setChecked(show_raw_);
  connect(raw, &QAction::toggled, this, &LearningCurvePlot::setShowRaw);
  QAction* log = menu.addAction(tr("Log y"));
  log->setCheckable(true);
  log->setChecked(log_y_);
  connect(log, &QAction::toggled, this, &LearningCurvePlot::setLogY);
  menu.addSeparator();
  populateExportMenu(&menu);
  menu.exec(plot_->mapToGlobal(pos));
}

void LearningCurvePlot::syncToolbar() {
  const QSignalBlocker b1(smoothing_slider_);
  const QSignalBlocker b2(x_axis_box_);
  const QSignalBlocker b3(aggregate_box_);
  const QSignalBlocker b4(log_button_);
  smoothing_slider_->setValue(static_cast<int>(std::lround(smoothing_ * kSliderSteps)));
  smoothing_label_->setText(QString::number(smoothing_, 'f', smoothing_ > 0.99 ? 3 : 2));
  x_axis_box_->setCurrentIndex(x_axis_box_->findData(QVariant::fromValue(x_axis_)));
  aggregate_box_->setCurrentIndex(aggregate_box_->findData(QVariant::fromValue(aggregate_)));
  log_button_->setChecked(log_y_);
}

void LearningCurvePlot::clear() {
  plot_->clearGraphs();
  runs_.clear();
  groups_.clear();
  plot_->legend->clearItems();
  autoscale_ = true;
  scheduleReplot();
}

int LearningCurvePlot::addRun(const QString& name, const QString& group) {
  const QString groupName = group.isEmpty() ? name : group;
  auto it = std::find_if(groups_.begin(), groups_.end(), [&](const Group& g) { return g.name == groupName; });
  if (it == groups_.end()) {
    Group g;
    g.name = groupName;
    const QColor color = seriesColor(static_cast<int>(groups_.size()));
    g.lower = plot_->addGraph();
    g.upper = plot_->addGraph();
    for (QCPGraph* edge : {g.lower, g.upper}) {
      edge->setLayer(QStringLiteral("band"));
      edge->setPen(Qt::NoPen);
    }
    g.upper->setBrush(withAlpha(color, 56));
    g.upper->setChannelFillGraph(g.lower);
    g.raw_mean = plot_->addGraph();
    g.raw_mean->setLayer(QStringLiteral("raw"));
    g.raw_mean->setPen(QPen(withAlpha(color, 70), 1));
    g.mean = plot_->addGraph();
    g.mean->setPen(QPen(color, 2));
    groups_.push_back(g);
    it = std::prev(groups_.end());
  }

  const int index = static_cast<int>(runs_.size());
  Run r;
  r.name = name;
  r.group = static_cast<int>(it - groups_.begin());
  r.color = index;
  r.ema = DebiasedEma(smoothing_);
  const QColor color = seriesColor(r.color);
  r.raw = plot_->addGraph();
  r.raw->setLayer(QStringLiteral("raw"));
  r.raw->setPen(QPen(withAlpha(color, 70), 1));
  r.smooth = plot_->addGraph();
  r.smooth->setPen(QPen(color, 2));
  it->runs.push_back(index);
  runs_.push_back(std::move(r));

  updateVisibility();
  scheduleReplot();
  return index;
}

int LearningCurvePlot::findRun(const QString& name) const {
  for (std::size_t i = 0; i < runs_.size(); ++i)
    if (runs_[i].name == name) return static_cast<int>(i);
  return -1;
}

int LearningCurvePlot::pointCount(int run) const {
  if (run < 0 || run >= runCount()) return 0;
  return static_cast<int>(runs_[static_cast<std::size_t>(run)].points.size());
}

void LearningCurvePlot::renameRun(int run, const QString& name) {
  if (run < 0 || run >= runCount()) return;
  runs_[static_cast<std::size_t>(run)].name = name;
  updateLegendNames();
  scheduleReplot();
}

QString LearningCurvePlot::runName(int run) const {
  return run >= 0 && run < runCount() ? runs_[static_cast<std::size_t>(run)].name : QString();
}

void LearningCurvePlot::appendEpisode(int run, double episode, double control_steps, double wall_time,
                                      double value) {
  if (run < 0 || run >= runCount()) return;
  Run& r = runs_[static_cast<std::size_t>(run)];
  const Point p{episode, control_steps, wall_time, value};
  r.points.push_back(p);
  const bool first = r.points.size() == 1;
  const double s = r.ema.push(value);
  r.smoothed.push_back(s);
  if (aggregate_ == Aggregate::None) {
    const double x = xOf(p);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.raw->addData(x, log_y_ && value <= 0.0 ? nan : value);
    r.smooth->addData(x, log_y_ && s <= 0.0 ? nan : s);
  }
  groups_[static_cast<std::size_t>(r.group)].dirty = true;
  if (first) updateLegendNames();  // a run without episodes has no entry
  scheduleReplot();
}

void LearningCurvePlot::clearRun(int run) {
  if (run < 0 || run >= runCount()) return;
  Run& r = runs_[static_cast<std::size_t>(run)];
  r.points.clear();
  r.smoothed.clear();
  r.ema = DebiasedEma(smoothing_);
  rebuildRunGraphs(r);
  groups_[static_cast<std::size_t>(r.group)].dirty = true;
  updateLegendNames();
  scheduleReplot();
}

double LearningCurvePlot::xOf(const Point& p) const {
  switch (x_axis_) {
    case XAxis::ControlSteps: return p.control_steps;
    case XAxis::WallTime: return p.wall_time;
    case XAxis::Episodes: break;
  }
  return p.episode;
}

QString LearningCurvePlot::defaultXLabel() const {
  switch (x_axis_) {
    case XAxis::ControlSteps: return tr("Control steps");
    case XAxis::WallTime: return tr("Wall time [s]");
    case XAxis::Episodes: break;
  }
  return tr("Episode");
}

void LearningCurvePlot::rebuildRunGraphs(Run& run) {
  const auto n = static_cast<qsizetype>(run.points.size());
  QVector<double> keys(n), raw(n), smooth(n);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (qsizetype i = 0; i < n; ++i) {
    const Point& p = run.points[static_cast<std::size_t>(i)];
    const double s = run.smoothed[static_cast<std::size_t>(i)];
    keys[i] = xOf(p);
    raw[i] = log_y_ && p.value <= 0.0 ? nan : p.value;
    smooth[i] = log_y_ && s <= 0.0 ? nan : s;
  }
  run.raw->setData(keys, raw);
  run.smooth->setData(keys, smooth);
}

void LearningCurvePlot::rebuildGroup(Group& group) {
  std::vector<std::vector<double>> xs, raws, smooths;
  for (int index : group.runs) {
    const Run& r = runs_[static_cast<std::size_t>(index)];
    std::vector<double> x, v;
    x.reserve(r.points.size());
    v.reserve(r.points.size());
    for (const Point& p : r.points) {
      x.push_back(xOf(p));
      v.push_back(p.value);
    }
    xs.push_back(std::move(x));
    raws.push_back(std::move(v));
    smooths.push_back(r.smoothed);
  }
  // The x of an aligned index is the runs' mean x: the episode number itself in episode mode,
  // a typical step count or time otherwise.
  const RunStats x = runStats(xs);
  const RunStats raw = runStats(raws);
  const RunStats smooth = runStats(smooths);
  const auto n = static_cast<qsizetype>(x.mean.size());
  QVector<double> keys(n), rawMean(n), mean(n), lower(n), upper(n);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto positive = [&](double v) { return log_y_ && v <= 0.0 ? nan : v; };
  for (qsizetype i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double spread = aggregate_ == Aggregate::MeanStderr ? smooth.stderr_of_mean[u] : smooth.stddev[u];
    keys[i] = x.mean[u];
    rawMean[i] = positive(raw.mean[u]);
    mean[i] = positive(smooth.mean[u]);
    lower[i] = positive(smooth.mean[u] - spread);
    upper[i] = positive(smooth.mean[u] + spread);
  }
  group.raw_mean->setData(keys, rawMean);
  group.mean->setData(keys, mean);
  group.lower->setData(keys, lower);
  group.upper->setData(keys, upper);
  group.dirty = false;
}

void LearningCurvePlot::resmoothAll() {
  for (Run& r : runs_) {
    r.ema = DebiasedEma(smoothing_);
    r.smoothed.clear();
    r.smoothed.reserve(r.points.size());
    for (const Point& p : r.points) r.smoothed.push_back(r.ema.push(p.value));
  }
}

void LearningCurvePlot::updateVisibility() {
  const bool each = aggregate_ == Aggregate::None;
  for (Run& r : runs_) {
    r.raw->setVisible(each && show_raw_);
    r.smooth->setVisible(each);
  }
  for (Group& g : groups_) {
    g.raw_mean->setVisible(!each && show_raw_);
    g.mean->setVisible(!each);
    g.lower->setVisible(!each);
    g.upper->setVisible(!each);
  }
  updateLegendNames();
}

void LearningCurvePlot::updateLegendNames() {
  plot_->legend->clearItems();
  if (aggregate_ == Aggregate::None) {
    for (const Run& r : runs_) {
      if (r.points.empty()) continue;  // a run reset before its first episode, or not begun
      const Group& g = groups_[static_cast<std::size_t>(r.group)];
      QString label = r.name;
      if (g.runs.size() > 1 && r.name == g.name) {
        const auto k = std::find(g.runs.begin(), g.runs.end(), &r - runs_.data()) - g.runs.begin();
        label = tr("%1 (run %2)").arg(r.name).arg(k + 1);
      }
      r.smooth->setName(label);
      r.smooth->addToLegend();
    }
  } else {
    const QString spread = aggregate_ == Aggregate::MeanStderr ? tr("s.e.") : tr("std");
    for (const Group& g : groups_) {
      const auto with_points = std::count_if(g.runs.begin(), g.runs.end(), [&](int i) {
        return !runs_[static_cast<std::size_t>(i)].points.empty();
      });
      if (with_points == 0) continue;
      g.mean->setName(with_points > 1 ? tr("%1 (mean ± %2, %3 runs)").arg(g.name, spread).arg(with_points)
                                      : g.name);
      g.mean->addToLegend();
    }
  }
  plot_->legend->setVisible(plot_->legend->itemCount() > 0);
}

void LearningCurvePlot::applyXTicker() {
  if (x_axis_ == XAxis::WallTime)
    plot_->xAxis->setTicker(QSharedPointer<QCPAxisTicker>::create());
  else
    plot_->xAxis->setTicker(QSharedPointer<IntegerTicker>::create());
}

void LearningCurvePlot::setXAxis(XAxis mode) {
  if (mode == x_axis_) return;
  x_axis_ = mode;
  applyXTicker();
  if (x_label_override_.isEmpty()) plot_->xAxis->setLabel(defaultXLabel());
  for (Run& r : runs_) rebuildRunGraphs(r);
  for (Group& g : groups_) g.dirty = true;
  autoscale_ = true;
  syncToolbar();
  scheduleReplot();
  Q_EMIT settingsChanged();
}

void LearningCurvePlot::setSmoothing(double weight) {
  weight = std::clamp(std::isfinite(weight) ? weight : 0.0, 0.0, kMaxSmoothing);
  if (weight == smoothing_) return;
  smoothing_ = weight;
  resmoothAll();
  for (Run& r : runs_) rebuildRunGraphs(r);
  for (Group& g : groups_) g.dirty = true;
  syncToolbar();
  scheduleReplot();
  Q_EMIT settingsChanged();
}

void LearningCurvePlot::setAggregate(Aggregate mode) {
  if (mode == aggregate_) return;
  aggregate_ = mode;
  // Run graphs are not fed while aggregated, so they are caught up here.
  if (mode == Aggregate::None) {
    for (Run& r : runs_) rebuildRunGraphs(r);
  }
  for (Group& g : groups_) g.dirty = true;
  updateVisibility();
  syncToolbar();
  scheduleReplot();
  Q_EMIT settingsChanged();
}

void LearningCurvePlot::setLogY(bool on) {
  if (on == log_y_) return;
  log_y_ = on;
  if (on) {
    plot_->yAxis->setScaleType(QCPAxis::stLogarithmic);
    plot_->yAxis->setTicker(QSharedPointer<QCPAxisTickerLog>::create());
  } else {
    plot_->yAxis->setScaleType(QCPAxis::stLinear);
    plot_->yAxis->setTicker(QSharedPointer<QCPAxisTicker>::create());
  }
  for (Run& r : runs_) rebuildRunGraphs(r);
  for (Group& g : groups_) g.dirty = true;
  autoscale_ = true;
  syncToolbar();
  scheduleReplot();
  Q_EMIT settingsChanged();
}

void LearningCurvePlot::setShowRaw(bool on) {
  if (on == show_raw_) return;
  show_raw_ = on;
  updateVisibility();
  scheduleReplot();
  Q_EMIT settingsChanged();
}

void LearningCurvePlot::setAutoscale(bool on) {
  autoscale_ = on;
  if (on) scheduleReplot();
}

void LearningCurvePlot::setTitle(const QString& title) {
  if (title.isEmpty()) {
    if (title_) {
      plot_->plotLayout()->remove(title_);
      plot_->plotLayout()->simplify();
      title_ = nullptr;
    }
  } else {
    if (!title_) {
      plot_->plotLayout()->insertRow(0);
      title_ = new QCPTextElement(plot_, title);
      QFont f = font();
      f.setBold(true);
      f.setPointSizeF(f.pointSizeF() * 1.15);
      title_->setFont(f);
      plot_->plotLayout()->addElement(0, 0, title_);
      applyTheme();
    }
    title_->setText(title);
  }
  scheduleReplot();
}

void LearningCurvePlot::setYLabel(const QString& label) {
  plot_->yAxis->setLabel(label);
  scheduleReplot();
}

void LearningCurvePlot::setXLabel(const QString& label) {
  x_label_override_ = label;
  plot_->xAxis->setLabel(label.isEmpty() ? defaultXLabel() : label);
  scheduleReplot();
}

void LearningCurvePlot::setToolbarVisible(bool visible) { toolbar_->setVisible(visible); }

void LearningCurvePlot::scheduleReplot() {
  pending_ = true;
  if (!replot_timer_.isActive()) replot_timer_.start();
}

void LearningCurvePlot::onTick() {
  if (!pending_) return;
  flush();
}

void LearningCurvePlot::flush() {
  pending_ = false;
  replot_timer_.stop();
  if (aggregate_ != Aggregate::None) {
    for (Group& g : groups_) {
      if (g.dirty) rebuildGroup(g);
    }
  }
  if (autoscale_) rescale();
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

void LearningCurvePlot::rescale() {
  bool any = false;
  for (int i = 0; i < plot_->graphCount() && !any; ++i) {
    any = plot_->graph(i)->visible() && !plot_->graph(i)->data()->isEmpty();
  }
  if (!any) return;
  plot_->rescaleAxes(true);
  // From the first point on the ranges make sense: a single episode is not at the centre of
  // -400..400, and a flat curve is not a range of width zero with one label twice.
  // QCustomPlot widens a zero-width range about its point; the data's own bounds are wanted.
  double x_max = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < plot_->graphCount(); ++i) {
    bool found = false;
    const QCPRange r = plot_->graph(i)->getKeyRange(found);
    if (found && plot_->graph(i)->visible()) x_max = std::max(x_max, r.upper);
  }
  if (std::isfinite(x_max)) {
    // Episodes and steps count from 0; a short run still shows a few whole ticks.
    const double span = x_axis_ == XAxis::WallTime ? 1.0 : 10.0;
    plot_->xAxis->setRange(0.0, std::max(x_max, span));
  }
  QCPRange y = plot_->yAxis->range();
  if (y.size() < 1e-9 * std::max(1.0, std::fabs(y.center()))) {
    const double half =
        log_y_ ? std::fabs(y.center()) * 0.5 : std::max(1.0, std::fabs(y.center()) * 0.1);
    y = QCPRange(y.center() - half, y.center() + half);
    plot_->yAxis->setRange(y);
  } else {
    plot_->yAxis->scaleRange(1.1);
  }
}

bool LearningCurvePlot::exportPng(const QString& path, int width, int height) {
  flush();
  return plot_->savePng(path, width, height);
}

bool LearningCurvePlot::exportSvg(const QString& path, int width, int height) {
  flush();
  if (width <= 0 || height <= 0) {
    const bool laidOut = plot_->width() > 50 && plot_->height() > 50;
    width = laidOut ? plot_->width() : 800;
    height = laidOut ? plot_->height() : 500;
  }
  const QByteArray svg = plotSvg(plot_, width, height, title_ ? title_->text() : tr("Learning curve"));
  QFile file(path);
  return !svg.isEmpty() && file.open(QIODevice::WriteOnly | QIODevice::Truncate) &&
         file.write(svg) == svg.size() && file.flush();
}

bool LearningCurvePlot::exportCsv(const QString& path) const {
  QFile file(path);
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text)) return false;
  QTextStream out(&file);
  out << "run,episode,control_steps,wall_time,value,ema\n";
  for (const Run& r : runs_) {
    const QString name = csvField(r.name);
    for (std::size_t i = 0; i < r.points.size(); ++i) {
      const Point& p = r.points[i];
      out << name << ',' << csvNumber(p.episode) << ',' << csvNumber(p.control_steps) << ','
          << csvNumber(p.wall_time) << ',' << csvNumber(p.value) << ',' << csvNumber(r.smoothed[i]) << '\n';
    }
  }
  out.flush();
  return out.status() == QTextStream::Ok && file.error() == QFileDevice::NoError;
}

QCPGraph* LearningCurvePlot::rawGraph(int run) const {
  return run >= 0 && run < runCount() ? runs_[static_cast<std::size_t>(run)].raw : nullptr;
}

QCPGraph* LearningCurvePlot::smoothedGraph(int run) const {
  return run >= 0 && run < runCount() ? runs_[static_cast<std::size_t>(run)].smooth : nullptr;
}

QCPGraph* LearningCurvePlot::meanGraph(int run) const {
  if (run < 0 || run >= runCount()) return nullptr;
  return groups_[static_cast<std::size_t>(runs_[static_cast<std::size_t>(run)].group)].mean;
}

void LearningCurvePlot::applyTheme() {
  applyPlotTheme(plot_, palette());
  QFont f = font();
  f.setPointSizeF(f.pointSizeF() * font_scale_);
  for (QCPAxis* axis : {plot_->xAxis, plot_->yAxis}) {
    axis->setTickLabelFont(f);
    axis->setLabelFont(f);
  }
  plot_->legend->setFont(f);
  if (title_) {
    QFont t = f;
    t.setBold(true);
    title_->setFont(t);
  }
}

void LearningCurvePlot::setFontScale(double scale) {
  font_scale_ = std::clamp(scale, 0.5, 4.0);
  applyTheme();
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

void LearningCurvePlot::changeEvent(QEvent* event) {
  QWidget::changeEvent(event);
  if (event->type() == QEvent::PaletteChange || event->type() == QEvent::StyleChange ||
      event->type() == QEvent::FontChange) {
    applyTheme();
    plot_->replot(QCustomPlot::rpQueuedReplot);
  }
}

}  // namespace skygraph::app
