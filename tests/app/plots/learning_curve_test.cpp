#include <qcustomplot.h>

#include <QFile>
#include <QImage>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <limits>
#include <vector>

#include "tests/support/images.h"
#include "app/plots/learning_curve.h"
#include "app/plots/probe_plot.h"
#include "app/plots/run_stats.h"
#include "app/plots/smoothing.h"

using skygraph::app::DebiasedEma;
using skygraph::app::LearningCurvePlot;
using skygraph::app::ProbePlot;
using skygraph::app::RunStats;

namespace {

using skygraph::test::luminanceVariance;

// A few runs of a rising, noisy return, enough to give a plot lines, bands and a legend.
void fillSampleRuns(LearningCurvePlot& plot) {
  for (int r = 0; r < 3; ++r) {
    const int run = plot.addRun(QStringLiteral("dcob"));
    for (int e = 0; e < 200; ++e) {
      const double v = -0.5 + 1.45 * (1.0 - std::exp(-e / (40.0 + 10.0 * r))) + 0.1 * std::sin(e * 1.7 + r);
      plot.appendEpisode(run, e, 100.0 * e, 0.01 * e, v);
    }
  }
}

}  // namespace

class LearningCurveTest : public QObject {
  Q_OBJECT

 private slots:
  void emaMatchesHandComputedValues() {
    // w = 0.6: ema_1 = 0.4 / 0.4, ema_2 = 0.24 / 0.64, ema_3 = 0.944 / 0.784.
    const std::vector<double> out = skygraph::app::debiasedEma({1.0, 0.0, 2.0}, 0.6);
    QCOMPARE(out.size(), std::size_t{3});
    QVERIFY(std::abs(out[0] - 1.0) < 1e-12);
    QVERIFY(std::abs(out[1] - 0.375) < 1e-12);
    QVERIFY(std::abs(out[2] - 0.944 / 0.784) < 1e-12);
  }

  void emaOfConstantIsConstant() {
    for (double v : skygraph::app::debiasedEma(std::vector<double>(50, 0.7), 0.95)) QVERIFY(std::abs(v - 0.7) < 1e-12);
  }

  void emaWithZeroWeightIsIdentity() {
    const std::vector<double> in{3.0, -1.0, 2.5, 8.0};
    QCOMPARE(skygraph::app::debiasedEma(in, 0.0), in);
  }

  void emaPassesNonFiniteThrough() {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<double> out = skygraph::app::debiasedEma({1.0, nan, 0.0}, 0.6);
    QVERIFY(std::isnan(out[1]));
    QVERIFY(std::abs(out[2] - 0.375) < 1e-12);
  }

  void incrementalEmaMatchesBatch() {
    std::vector<double> in;
    for (int i = 0; i < 100; ++i) in.push_back(std::sin(i * 0.3));
    const std::vector<double> batch = skygraph::app::debiasedEma(in, 0.9);
    DebiasedEma ema(0.9);
    for (std::size_t i = 0; i < in.size(); ++i) QCOMPARE(ema.push(in[i]), batch[i]);
  }

  void appendingGrowsGraphData() {
    LearningCurvePlot plot;
    const int run = plot.addRun(QStringLiteral("a"));
    QVERIFY(plot.rawGraph(run));
    QCOMPARE(plot.rawGraph(run)->data()->size(), 0);
    for (int e = 0; e < 25; ++e) plot.appendEpisode(run, e, 10.0 * e, 0.1 * e, 0.5);
    QCOMPARE(plot.rawGraph(run)->data()->size(), 25);
    QCOMPARE(plot.smoothedGraph(run)->data()->size(), 25);
    plot.appendEpisode(run, 25, 250, 2.5, 0.5);
    QCOMPARE(plot.rawGraph(run)->data()->size(), 26);
    plot.appendEpisode(run + 7, 0, 0, 0, 0);  // unknown runs are ignored
  }

  void runStatsByHand() {
    // Per index: {1,3,2} -> mean 2, std 1; {2,4,6} -> 4, 2; {3,5,4} -> 4, 1 (sample std).
    const RunStats s = skygraph::app::runStats({{1, 2, 3}, {3, 4, 5}, {2, 6, 4}});
    const std::vector<double> mean{2, 4, 4}, sd{1, 2, 1};
    for (std::size_t i = 0; i < 3; ++i) {
      QVERIFY(std::abs(s.mean[i] - mean[i]) < 1e-12);
      QVERIFY(std::abs(s.stddev[i] - sd[i]) < 1e-12);
      QVERIFY(std::abs(s.stderr_of_mean[i] - sd[i] / std::sqrt(3.0)) < 1e-12);
      QCOMPARE(s.count[i], 3);
    }
  }

  void runStatsRaggedRuns() {
    const RunStats s = skygraph::app::runStats({{1, 2, 3}, {3}});
    QCOMPARE(s.mean.size(), std::size_t{3});
    QCOMPARE(s.count[0], 2);
    QCOMPARE(s.count[2], 1);
    QCOMPARE(s.mean[2], 3.0);
    QCOMPARE(s.stddev[2], 0.0);
  }

  void aggregateDrawsTheMean() {
    LearningCurvePlot plot;
    plot.setSmoothing(0.0);
    const std::vector<std::vector<double>> runs{{1, 2, 3}, {3, 4, 5}, {2, 6, 4}};
    for (const auto& values : runs) {
      const int run = plot.addRun(QStringLiteral("graph"));
      for (std::size_t e = 0; e < values.size(); ++e) plot.appendEpisode(run, double(e), 0, 0, values[e]);
    }
    plot.setAggregate(LearningCurvePlot::Aggregate::MeanStd);
    plot.flush();
    QCPGraph* mean = plot.meanGraph(0);
    QVERIFY(mean);
    QCOMPARE(plot.meanGraph(2), mean);
    QVERIFY(mean->visible());
    QVERIFY(!plot.smoothedGraph(0)->visible());
    QCOMPARE(mean->data()->size(), 3);
    const std::vector<double> expected{2, 4, 4};
    for (int i = 0; i < 3; ++i) {
      QCOMPARE(mean->data()->at(i)->key, double(i));
      QVERIFY(std::abs(mean->data()->at(i)->value - expected[std::size_t(i)]) < 1e-12);
    }
    // The band edges are mean -+ std: look for them among the plot's graphs.
    bool foundUpper = false;
    for (int g = 0; g < plot.customPlot()->graphCount(); ++g) {
      QCPGraph* graph = plot.customPlot()->graph(g);
      if (graph->data()->size() == 3 && std::abs(graph->data()->at(1)->value - 6.0) < 1e-12) foundUpper = true;
    }
    QVERIFY(foundUpper);
  }

  void xAxisModeSelectsTheKeys() {
    LearningCurvePlot plot;
    const int run = plot.addRun(QStringLiteral("a"));
    plot.appendEpisode(run, 3, 300, 1.5, 0.2);
    QCOMPARE(plot.rawGraph(run)->data()->at(0)->key, 3.0);
    plot.setXAxis(LearningCurvePlot::XAxis::ControlSteps);
    QCOMPARE(plot.rawGraph(run)->data()->at(0)->key, 300.0);
    plot.setXAxis(LearningCurvePlot::XAxis::WallTime);
    QCOMPARE(plot.rawGraph(run)->data()->at(0)->key, 1.5);
    plot.appendEpisode(run, 4, 400, 2.0, 0.3);
    QCOMPARE(plot.rawGraph(run)->data()->at(1)->key, 2.0);
  }

  void smoothingChangeResmooths() {
    LearningCurvePlot plot;
    const int run = plot.addRun(QStringLiteral("a"));
    for (double v : {1.0, 0.0, 2.0}) plot.appendEpisode(run, 0, 0, 0, v);
    plot.setXAxis(LearningCurvePlot::XAxis::Episodes);
    plot.setSmoothing(0.6);
    plot.setSmoothing(0.0);
    QCOMPARE(plot.smoothedGraph(run)->data()->at(1)->value, 0.0);
    plot.setSmoothing(0.6);
    QVERIFY(std::abs(plot.smoothedGraph(run)->data()->at(1)->value - 0.375) < 1e-12);
  }

  void csvExport() {
    QTemporaryDir dir;
    LearningCurvePlot plot;
    plot.setSmoothing(0.5);
    const int a = plot.addRun(QStringLiteral("seed 1"));
    const int b = plot.addRun(QStringLiteral("x,\"y\""));
    plot.appendEpisode(a, 0, 115, 0.25, 1.0);
    plot.appendEpisode(a, 1, 230, 0.5, 3.0);
    plot.appendEpisode(b, 0, 12, 0.125, -0.5);
    const QString path = dir.filePath(QStringLiteral("curve.csv"));
    QVERIFY(plot.exportCsv(path));
    QFile file(path);
    QVERIFY(file.open(QIODevice::ReadOnly | QIODevice::Text));
    const QStringList lines = QString::fromUtf8(file.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), 4);
    QCOMPARE(lines[0], QStringLiteral("run,episode,control_steps,wall_time,value,ema"));
    QCOMPARE(lines[1], QStringLiteral("seed 1,0,115,0.25,1,1"));
    const QStringList second = lines[2].split(QLatin1Char(','));
    QCOMPARE(second.size(), 6);
    QCOMPARE(second.mid(0, 5), (QStringList{"seed 1", "1", "230", "0.5", "3"}));
    // ema_2 = (0.5 * 0.5 + 0.5 * 3) / (1 - 0.25)
    QVERIFY(std::abs(second[5].toDouble() - 1.75 / 0.75) < 1e-12);
    QCOMPARE(lines[3], QStringLiteral("\"x,\"\"y\"\"\",0,12,0.125,-0.5,-0.5"));
  }

  void pngExportIsNotBlank() {
    QTemporaryDir dir;
    LearningCurvePlot plot;
    plot.setTitle(QStringLiteral("Maze2D"));
    fillSampleRuns(plot);
    for (auto mode : {LearningCurvePlot::Aggregate::None, LearningCurvePlot::Aggregate::MeanStd}) {
      plot.setAggregate(mode);
      const QString path = dir.filePath(QStringLiteral("curve.png"));
      QVERIFY(plot.exportPng(path, 800, 500));
      const QImage image(path);
      QCOMPARE(image.size(), QSize(800, 500));
      QVERIFY(luminanceVariance(image) > 0.0);
    }
  }

  void svgExportIsSvg() {
    QTemporaryDir dir;
    LearningCurvePlot plot;
    fillSampleRuns(plot);
    const QString path = dir.filePath(QStringLiteral("curve.svg"));
    QVERIFY(plot.exportSvg(path, 640, 400));
    QFile file(path);
    QVERIFY(file.open(QIODevice::ReadOnly));
    const QByteArray head = file.read(256).trimmed();
    QVERIFY2(head.startsWith("<?xml") || head.startsWith("<svg"), head.constData());
    file.seek(0);
    const QByteArray body = file.readAll();
    QVERIFY(body.contains("<polyline") || body.contains("<path"));
  }

  void logScaleHidesNonPositiveValues() {
    LearningCurvePlot plot;
    const int run = plot.addRun(QStringLiteral("loss"));
    plot.setLogY(true);
    plot.appendEpisode(run, 0, 0, 0, -1.0);
    plot.appendEpisode(run, 1, 0, 0, 10.0);
    QVERIFY(std::isnan(plot.rawGraph(run)->data()->at(0)->value));
    QCOMPARE(plot.rawGraph(run)->data()->at(1)->value, 10.0);
    QCOMPARE(plot.customPlot()->yAxis->scaleType(), QCPAxis::stLogarithmic);
  }

  void clearForgetsRuns() {
    LearningCurvePlot plot;
    fillSampleRuns(plot);
    plot.clear();
    QCOMPARE(plot.runCount(), 0);
    QCOMPARE(plot.customPlot()->graphCount(), 0);
    QCOMPARE(plot.addRun(QStringLiteral("again")), 0);
  }

  void probePlotScrollsAndExports() {
    QTemporaryDir dir;
    ProbePlot probe;
    probe.setTimeWindow(5.0);
    const int a = probe.addSeries(QStringLiteral("q"));
    const int b = probe.addSeries(QStringLiteral("td error"));
    QCOMPARE(probe.findSeries(QStringLiteral("td error")), b);
    QCOMPARE(probe.findSeries(QStringLiteral("none")), -1);
    for (int i = 0; i < 200; ++i) {
      probe.append(a, 0.1 * i, std::sin(0.1 * i));
      probe.append(b, 0.1 * i, 0.3 * std::cos(0.23 * i));
    }
    QCOMPARE(probe.graph(a)->data()->size(), 200);
    probe.flush();
    QVERIFY(std::abs(probe.customPlot()->xAxis->range().upper - 19.9) < 1e-9);
    QVERIFY(std::abs(probe.customPlot()->xAxis->range().size() - 5.0) < 1e-9);
    probe.setHistory(2.0);
    probe.flush();
    QVERIFY(probe.graph(a)->data()->size() < 200);  // the history keeps at least the window
    QVERIFY(probe.graph(a)->data()->size() >= 50);
    const QString path = dir.filePath(QStringLiteral("probe.png"));
    QVERIFY(probe.exportPng(path, 600, 300));
    QVERIFY(luminanceVariance(QImage(path)) > 0.0);
  }
};

QTEST_MAIN(LearningCurveTest)
#include "learning_curve_test.moc"
