#include "app/plots/sweep_figure.h"

#include <qcustomplot.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "app/plots/plot_export.h"

namespace skygraph::app {

namespace {

// Okabe and Ito's colors, which color-blind readers tell apart, each with its own dashes
// (in pen widths), so the curves differ in grey print too.
struct LineStyle {
  QRgb color;
  QVector<qreal> dashes;  // empty: solid
};
const std::array<LineStyle, 8> kStyles = {{
    {0x0072b2, {}},
    {0xd55e00, {5, 2.5}},
    {0x009e73, {1.2, 1.8}},
    {0x000000, {6, 2, 1.2, 2}},
    {0xcc79a7, {11, 3}},
    {0xe69f00, {5, 2, 1.2, 2, 1.2, 2}},
    {0x56b4e9, {2.5, 2.5}},
    {0x7f7f7f, {9, 2, 3, 2}},
}};

QPen curvePen(int i) {
  const LineStyle& s = kStyles[static_cast<size_t>(i) % kStyles.size()];
  QPen pen(QColor(s.color), 2.0);
  pen.setCapStyle(Qt::FlatCap);
  if (!s.dashes.isEmpty()) pen.setDashPattern(s.dashes);
  return pen;
}

QColor bandColor(int i) {
  QColor c(kStyles[static_cast<size_t>(i) % kStyles.size()].color);
  c.setAlpha(48);
  return c;
}

QFont font(int pixels, bool bold = false) {
  QFont f(QStringLiteral("DejaVu Sans"));
  f.setStyleHint(QFont::SansSerif);
  f.setPixelSize(pixels);
  f.setBold(bold);
  return f;
}

QString runCount(const Sweep& s, const ConditionSummary& c) {
  const std::size_t complete = s.seeds.size() - c.seeds_incomplete.size();
  if (complete == c.runs_begun)
    return c.runs_begun == 1 ? QStringLiteral("1 run")
                             : QStringLiteral("%1 runs").arg(c.runs_begun);
  return QStringLiteral("%1 runs, %2 complete").arg(c.runs_begun).arg(complete);
}

}  // namespace

SweepFigure::SweepFigure(const Sweep& sweep, const SweepSummary& summary)
    : plot_(std::make_unique<QCustomPlot>()), title_(QString::fromStdString(sweepTitle(sweep))) {
  QCustomPlot* p = plot_.get();
  // A widget never shown gets no resize event: the layout's size is set here, so that the
  // figure's axes map values as the PNG and the SVG draw them.
  p->resize(kSize);
  p->setViewport(QRect(QPoint(0, 0), kSize));
  p->setBackground(Qt::white);
  p->setAntialiasedElements(QCP::aePlottables | QCP::aeFills | QCP::aeLegendItems);
  p->setAutoAddPlottableToLegend(false);
  p->addLayer(QStringLiteral("band"), p->layer(QStringLiteral("main")), QCustomPlot::limBelow);

  QCPAxisRect* rect = p->axisRect();
  rect->setupFullAxesBox(true);
  const QPen ink(Qt::black, 1);
  for (QCPAxis* axis : rect->axes()) {
    axis->setBasePen(ink);
    axis->setTickPen(ink);
    axis->setSubTickPen(ink);
    axis->setTickLengthIn(0);
    axis->setTickLengthOut(5);
    axis->setSubTickLengthIn(0);
    axis->setSubTickLengthOut(2);
    axis->setTickLabelFont(font(13));
    axis->setLabelFont(font(15));
    axis->setTickLabelColor(Qt::black);
    axis->setLabelColor(Qt::black);
    axis->grid()->setPen(QPen(QColor(0, 0, 0, 28), 1));
    axis->grid()->setZeroLinePen(QPen(QColor(0, 0, 0, 28), 1));
  }
  for (QCPAxis* axis : {p->xAxis2, p->yAxis2}) axis->grid()->setVisible(false);
  // Room on the right for the last episode's label, which QCustomPlot leaves out when clipped.
  rect->setAutoMargins(QCP::msLeft | QCP::msTop | QCP::msBottom);
  rect->setMargins(QMargins(0, 0, 24, 0));
  p->xAxis->setLabel(QStringLiteral("episode"));
  p->yAxis->setLabel(QStringLiteral("return"));

  // Title, a line on what the curves are, the axes, then the legend in rows beneath.
  p->plotLayout()->insertRow(0);
  p->plotLayout()->insertRow(1);
  auto* title = new QCPTextElement(p, title_, font(17, true));
  title->setTextColor(Qt::black);
  p->plotLayout()->addElement(0, 0, title);
  const QString filter =
      sweep.filter_episodes > 0
          ? QStringLiteral("low-pass filtered with a time constant of %1 episodes")
                .arg(sweep.filter_episodes)
          : QStringLiteral("not filtered");
  auto* caption = new QCPTextElement(
      p, QStringLiteral("Mean return over each condition's seeds, %1").arg(filter), font(13));
  caption->setTextColor(QColor(60, 60, 60));
  p->plotLayout()->addElement(1, 0, caption);

  // The legend centred beneath: between two empty cells that take the width it leaves.
  QCPLegend* legend = p->legend;
  legend->setVisible(true);
  rect->insetLayout()->take(legend);
  auto* row = new QCPLayoutGrid;
  p->plotLayout()->addElement(3, 0, row);
  p->plotLayout()->setRowStretchFactor(3, 0.001);
  row->addElement(0, 0, new QCPLayoutElement(p));
  row->addElement(0, 1, legend);
  row->addElement(0, 2, new QCPLayoutElement(p));
  row->setColumnStretchFactors({1, 0.001, 1});
  legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  legend->setWrap(3);
  legend->setFont(font(13));
  legend->setTextColor(Qt::black);
  legend->setBorderPen(Qt::NoPen);
  legend->setBrush(Qt::NoBrush);
  legend->setIconSize(40, 14);
  legend->setColumnSpacing(14);
  legend->setMargins(QMargins(0, 2, 0, 0));

  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (size_t i = 0; i < summary.conditions.size(); ++i) {
    const ConditionSummary& c = summary.conditions[i];
    Series series;
    if (!c.episodes.empty()) {
      // The band is filtered as the curve is: the filter is linear, so it is the filtered
      // mean +- the filtered half-width of the 95% interval.
      std::vector<double> lower, upper;
      for (const SeedStat& st : c.episodes) {
        lower.push_back(st.mean - st.half);
        upper.push_back(st.mean + st.half);
      }
      lower = lowPass(lower, sweep.filter_episodes);
      upper = lowPass(upper, sweep.filter_episodes);
      QVector<double> keys, mean, lo, hi;
      for (size_t e = 0; e < c.episodes.size(); ++e) {
        keys.push_back(static_cast<double>(e));
        mean.push_back(c.filtered[e]);
        lo.push_back(lower[e]);
        hi.push_back(upper[e]);
        low = std::min({low, lower[e], c.filtered[e]});
        high = std::max({high, upper[e], c.filtered[e]});
      }
      const int k = static_cast<int>(i);
      series.low = p->addGraph();
      series.high = p->addGraph();
      for (QCPGraph* edge : {series.low, series.high}) {
        edge->setLayer(QStringLiteral("band"));
        edge->setPen(Qt::NoPen);
      }
      series.low->setData(keys, lo, true);
      series.high->setData(keys, hi, true);
      series.high->setBrush(bandColor(k));
      series.high->setChannelFillGraph(series.low);
      series.curve = p->addGraph();
      series.curve->setPen(curvePen(k));
      series.curve->setData(keys, mean, true);
      series.curve->setName(
          QStringLiteral("%1 (%2)").arg(QString::fromStdString(c.id), runCount(sweep, c)));
      series.curve->addToLegend();
    }
    series_.push_back(series);
  }
  // The band's own entry, on a line of its own beneath, says what it is.
  QCPGraph* band = p->addGraph();
  band->setPen(Qt::NoPen);
  band->setBrush(QColor(0, 0, 0, 48));
  band->setName(QStringLiteral("shaded: 95% interval of the mean (Student's t)"));
  auto* band_legend = new QCPLegend;
  row->addElement(1, 1, band_legend);
  band_legend->setFont(legend->font());
  band_legend->setTextColor(Qt::black);
  band_legend->setBorderPen(Qt::NoPen);
  band_legend->setBrush(Qt::NoBrush);
  band_legend->setIconSize(legend->iconSize());
  band_legend->setMargins(QMargins(0, 0, 0, 0));
  band_legend->addItem(new QCPPlottableLegendItem(band_legend, band));

  // To the sweep's last episode and its round end (0-1000 for episodes 0-999).
  p->xAxis->setRange(0, std::max<double>(1, static_cast<double>(sweep.episodes)));
  if (std::isfinite(low)) {
    const double pad = std::max(1e-9, (high - low) * 0.04);
    p->yAxis->setRange(low - pad, high + pad);
  }
  p->replot();
}

SweepFigure::~SweepFigure() = default;

QByteArray SweepFigure::png() const {
  return plotPng(plot_.get(), kSize.width(), kSize.height(), kPngScale);
}

QByteArray SweepFigure::svg() const {
  return plotSvg(plot_.get(), kSize.width(), kSize.height(), title_);
}

QCPGraph* SweepFigure::curve(int condition) const {
  return condition >= 0 && condition < static_cast<int>(series_.size())
             ? series_[static_cast<size_t>(condition)].curve
             : nullptr;
}
QCPGraph* SweepFigure::bandLow(int condition) const {
  return condition >= 0 && condition < static_cast<int>(series_.size())
             ? series_[static_cast<size_t>(condition)].low
             : nullptr;
}
QCPGraph* SweepFigure::bandHigh(int condition) const {
  return condition >= 0 && condition < static_cast<int>(series_.size())
             ? series_[static_cast<size_t>(condition)].high
             : nullptr;
}

}  // namespace skygraph::app
