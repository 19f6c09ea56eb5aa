// A sweep's learning curves as a figure for a paper: per condition the mean return per episode
// over its seeds, low-pass filtered as the sweep file says (the thesis's figure captions), with
// its 95% interval as a band; white, black ink, colors that differ in lightness and line styles
// that differ too, so that it reads in grey. Drawn by skygraph-plot for the report.
#pragma once

#include <QByteArray>
#include <QSize>
#include <QString>
#include <memory>
#include <vector>

#include "engine/sweep/sweep_file.h"
#include "engine/sweep/sweep_summary.h"

class QCustomPlot;
class QCPGraph;

namespace skygraph::app {

class SweepFigure {
 public:
  // Logical size; the PNG is drawn at kPngScale times it.
  static constexpr QSize kSize{800, 500};
  static constexpr double kPngScale = 1.5;

  SweepFigure(const Sweep& sweep, const SweepSummary& summary);
  ~SweepFigure();

  QString title() const { return title_; }
  QByteArray png() const;
  QByteArray svg() const;

  // For tests: the plot, laid out at kSize, and each condition's curve and band edges (in the
  // sweep's order; null for a condition without episodes).
  QCustomPlot* plot() const { return plot_.get(); }
  QCPGraph* curve(int condition) const;
  QCPGraph* bandLow(int condition) const;
  QCPGraph* bandHigh(int condition) const;

 private:
  struct Series {
    QCPGraph *curve = nullptr, *low = nullptr, *high = nullptr;
  };
  std::unique_ptr<QCustomPlot> plot_;
  std::vector<Series> series_;
  QString title_;
};

}  // namespace skygraph::app
