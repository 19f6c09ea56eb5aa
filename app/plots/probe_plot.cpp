#include "app/plots/probe_plot.h"

#include <qcustomplot.h>

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "app/plots/plot_theme.h"

namespace skygraph::app {

namespace {

constexpr int kReplotIntervalMs = 50;

}  // namespace

ProbePlot::ProbePlot(QWidget* parent) : QWidget(parent), plot_(new QCustomPlot(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);

  toolbar_ = new QWidget(this);
  auto* row = new QHBoxLayout(toolbar_);
  row->setContentsMargins(4, 2, 4, 2);
  row->setSpacing(6);
  row->addWidget(new QLabel(tr("Window"), toolbar_));
  window_box_ = new QComboBox(toolbar_);
  for (double w : {1.0, 5.0, 10.0, 30.0, 60.0, 300.0}) window_box_->addItem(tr("%1 s").arg(w), w);
  window_box_->addItem(tr("All"), 0.0);
  window_box_->setCurrentIndex(window_box_->findData(window_));
  row->addWidget(window_box_);
  connect(window_box_, &QComboBox::activated, this,
          [this](int i) { setTimeWindow(window_box_->itemData(i).toDouble()); });
  row->addStretch(1);
  follow_button_ = new QToolButton(toolbar_);
  follow_button_->setText(tr("Follow"));
  follow_button_->setCheckable(true);
  follow_button_->setChecked(true);
  follow_button_->setToolTip(tr("Scroll with the newest data (double click the plot)"));
  row->addWidget(follow_button_);
  connect(follow_button_, &QToolButton::toggled, this, &ProbePlot::setFollow);
  auto* clearButton = new QToolButton(toolbar_);
  clearButton->setText(tr("Clear"));
  clearButton->setToolTip(tr("Forget the recorded values, keep the series"));
  row->addWidget(clearButton);
  connect(clearButton, &QToolButton::clicked, this, [this] {
    for (QCPGraph* g : graphs_) g->data()->clear();
    has_data_ = false;
    scheduleReplot();
  });
  layout->addWidget(toolbar_);
  layout->addWidget(plot_, 1);

  plot_->setAntialiasedElements(QCP::aePlottables | QCP::aeLegendItems);
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot_->legend->setVisible(true);
  plot_->axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignTop | Qt::AlignLeft);
  plot_->xAxis->setLabel(tr("Time [s]"));
  connect(plot_, &QCustomPlot::mouseWheel, this, [this] { setFollow(false); });
  connect(plot_, &QCustomPlot::mouseMove, this, [this](QMouseEvent* e) {
    if (e->buttons() & Qt::LeftButton) setFollow(false);
  });
  connect(plot_, &QCustomPlot::mouseDoubleClick, this, [this] { setFollow(true); });

  replot_timer_.setSingleShot(true);
  replot_timer_.setInterval(kReplotIntervalMs);
  connect(&replot_timer_, &QTimer::timeout, this, [this] {
    if (pending_) flush();
  });
  applyPlotTheme(plot_, palette());
}

ProbePlot::~ProbePlot() = default;

void ProbePlot::clear() {
  plot_->clearGraphs();
  graphs_.clear();
  has_data_ = false;
  scheduleReplot();
}

int ProbePlot::addSeries(const QString& name) {
  QCPGraph* g = plot_->addGraph();
  g->setName(name);
  g->setPen(QPen(seriesColor(static_cast<int>(graphs_.size())), 1.6));
  graphs_.push_back(g);
  scheduleReplot();
  return static_cast<int>(graphs_.size()) - 1;
}

int ProbePlot::findSeries(const QString& name) const {
  for (std::size_t i = 0; i < graphs_.size(); ++i) {
    if (graphs_[i]->name() == name) return static_cast<int>(i);
  }
  return -1;
}

void ProbePlot::append(int series, double t, double value) {
  if (series < 0 || series >= seriesCount() || !std::isfinite(t)) return;
  graphs_[static_cast<std::size_t>(series)]->addData(t, value);
  latest_t_ = has_data_ ? std::max(latest_t_, t) : t;
  has_data_ = true;
  scheduleReplot();
}

void ProbePlot::setTimeWindow(double seconds) {
  window_ = std::isfinite(seconds) ? std::max(0.0, seconds) : 0.0;
  const QSignalBlocker block(window_box_);
  window_box_->setCurrentIndex(window_box_->findData(window_));
  setFollow(true);
}

void ProbePlot::setHistory(double seconds) {
  if (std::isfinite(seconds) && seconds > 0.0) history_ = seconds;
  scheduleReplot();
}

void ProbePlot::setFollow(bool on) {
  follow_ = on;
  const QSignalBlocker block(follow_button_);
  follow_button_->setChecked(on);
  if (on) scheduleReplot();
}

void ProbePlot::setTimeLabel(const QString& label) {
  plot_->xAxis->setLabel(label);
  scheduleReplot();
}

void ProbePlot::setYLabel(const QString& label) {
  plot_->yAxis->setLabel(label);
  scheduleReplot();
}

void ProbePlot::setToolbarVisible(bool visible) { toolbar_->setVisible(visible); }

QCPGraph* ProbePlot::graph(int series) const {
  return series >= 0 && series < seriesCount() ? graphs_[static_cast<std::size_t>(series)] : nullptr;
}

void ProbePlot::scheduleReplot() {
  pending_ = true;
  if (!replot_timer_.isActive()) replot_timer_.start();
}

void ProbePlot::updateRanges() {
  if (!has_data_) return;
  // Trimming here rather than per sample keeps append() O(1).
  const double keepFrom = latest_t_ - std::max(history_, window_);
  for (QCPGraph* g : graphs_) g->data()->removeBefore(keepFrom);
  if (!follow_) return;

  QCPRange keys;
  if (window_ > 0.0) {
    keys = QCPRange(latest_t_ - window_, latest_t_);
  } else {
    bool found = false;
    bool first = true;
    for (QCPGraph* g : graphs_) {
      const QCPRange r = g->getKeyRange(found);
      if (!found) continue;
      if (first) keys = r;
      else keys.expand(r);
      first = false;
    }
    if (first) return;
  }
  if (keys.size() <= 0.0) keys = QCPRange(keys.lower - 0.5, keys.upper + 0.5);
  plot_->xAxis->setRange(keys);

  QCPRange values;
  bool first = true;
  for (QCPGraph* g : graphs_) {
    bool found = false;
    const QCPRange r = g->getValueRange(found, QCP::sdBoth, keys);
    if (!found) continue;
    if (first) values = r;
    else values.expand(r);
    first = false;
  }
  if (first) return;
  // A constant probe still gets a readable axis around its value.
  const double pad = values.size() > 0.0 ? values.size() * 0.08 : std::max(std::abs(values.center()) * 0.1, 0.5);
  plot_->yAxis->setRange(values.lower - pad, values.upper + pad);
}

void ProbePlot::flush() {
  pending_ = false;
  replot_timer_.stop();
  updateRanges();
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

bool ProbePlot::exportPng(const QString& path, int width, int height) {
  flush();
  return plot_->savePng(path, width, height);
}

void ProbePlot::changeEvent(QEvent* event) {
  QWidget::changeEvent(event);
  if (event->type() == QEvent::PaletteChange || event->type() == QEvent::StyleChange) {
    applyPlotTheme(plot_, palette());
    plot_->replot(QCustomPlot::rpQueuedReplot);
  }
}

}  // namespace skygraph::app
