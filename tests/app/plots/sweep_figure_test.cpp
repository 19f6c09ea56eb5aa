// skygraph-plot through its binary, without a display: the PNG's curves and bands are where the
// sweep's numbers put them (probed against the same figure laid out here), the SVG holds them as
// paths, and bad input is refused with exit 2.
#include "app/plots/sweep_figure.h"

#include <qcustomplot.h>

#include <QFile>
#include <QImage>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "engine/sweep/sweep_directory.h"
#include "engine/sweep/sweep_summary.h"

using skygraph::app::SweepFigure;

namespace {

struct Result {
  int code = -1;
  QString out, err;
};

QString quoted(const QString& s) {
  QString q = s;
  q.replace("'", "'\\''");
  return "'" + q + "'";
}

// skygraph-plot as a user's shell starts it, with no display and no Qt platform set.
Result plot(const QStringList& args, const QString& tmp) {
  QString cmd =
      "env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM " + quoted(SKYGRAPH_PLOT_BINARY);
  for (const QString& a : args) cmd += " " + quoted(a);
  cmd += " >" + quoted(tmp + "/out") + " 2>" + quoted(tmp + "/err");
  const int status = std::system(cmd.toUtf8().constData());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  QFile o(tmp + "/out"), e(tmp + "/err");
  if (o.open(QIODevice::ReadOnly)) r.out = o.readAll();
  if (e.open(QIODevice::ReadOnly)) r.err = e.readAll();
  return r;
}

// Channels within `tol` of `c`.
bool near(QRgb p, QColor c, int tol) {
  return std::abs(qRed(p) - c.red()) <= tol && std::abs(qGreen(p) - c.green()) <= tol &&
         std::abs(qBlue(p) - c.blue()) <= tol;
}

// Whether a pixel within `r` pixels of (x, y) is within `tol` of `c`.
bool anyNear(const QImage& img, int x, int y, int r, QColor c, int tol) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (img.valid(x + dx, y + dy) && near(img.pixel(x + dx, y + dy), c, tol)) return true;
  return false;
}

// A color at `alpha` over white, as the band is drawn.
QColor overWhite(QColor c, int alpha) {
  const auto mix = [alpha](int v) { return 255 - (255 - v) * alpha / 255; };
  return QColor(mix(c.red()), mix(c.green()), mix(c.blue()));
}

}  // namespace

class SweepFigureTest : public QObject {
  Q_OBJECT

  QTemporaryDir tmp_;
  QString sweep_;  // a sweep directory with made-up returns

  // Each seed's return is constant, so the mean, its 95% interval and the filtered curve are
  // known: "high" 0.8 +- 0.1 over seeds, "low" -0.5 +- 0.05.
  static double returnOf(const QString& condition, int seed) {
    return condition == "high" ? 0.8 + 0.1 * (seed - 2) : -0.5 + 0.05 * (seed - 2);
  }

 private slots:
  void initTestCase() {
    QVERIFY(tmp_.isValid());
    const QString file = tmp_.path() + "/fig.sweep.json";
    QFile f(file);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(QString(R"({"skygraph_sweep": 1, "name": "made-up curves", "figure": "9.1",
      "episodes": 100, "seeds": [1, 2, 3], "summary": {"filter_episodes": 5},
      "conditions": [{"id": "high", "graph": "%1"}, {"id": "low", "graph": "%1"}]})")
                .arg(QString(SKYGRAPH_SOURCE_DIR) + "/graphs/tutorial/chain_walk.json")
                .toUtf8());
    f.close();
    sweep_ = tmp_.path() + "/sweep";
    // --slurm-script makes the sweep's directory and runs nothing: the rows are written here.
    const QString cmd = QString("'%1' sweep '%2' --out '%3' --slurm-script > /dev/null 2>&1")
                            .arg(SKYGRAPH_RUN_BINARY, file, sweep_);
    QCOMPARE(std::system(cmd.toUtf8().constData()), 0);
  }

  void aSweepWithoutEpisodesIsRefused() {
    const Result r = plot({sweep_, "--out", tmp_.path() + "/none"}, tmp_.path());
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("no run of the sweep 'made-up curves' has finished an episode yet"),
             qPrintable(r.err));
    QVERIFY(!QFile::exists(tmp_.path() + "/none.png"));
  }

  void curvesAndBandsAreWhereTheNumbersPutThem() {
    for (const QString c : {"high", "low"})
      for (int seed = 1; seed <= 3; ++seed) {
        const QString dir = QString("%1/%2/seed-%3").arg(sweep_, c).arg(seed);
        QVERIFY(QDir().mkpath(dir));
        std::ofstream csv((dir + "/episodes.csv").toStdString());
        csv << "episode,return,steps,actions,sim_time,wall_time\n";
        for (int e = 0; e < 100; ++e) csv << e << "," << returnOf(c, seed) << ",10,10,1,0.01\n";
      }
    const QString stem = tmp_.path() + "/figure";
    const Result r = plot({sweep_, "--out", stem}, tmp_.path());
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains("(2 conditions, 6 runs)"), qPrintable(r.out));
    const QImage png(stem + ".png");
    QCOMPARE(png.size(), SweepFigure::kSize * SweepFigure::kPngScale);

    // The same figure here, for where its axes put a value.
    skygraph::Sweep sweep;
    QCOMPARE(QString::fromStdString(skygraph::readSweepDirectory(sweep_.toStdString(), sweep)),
             QString());
    const skygraph::SweepSummary summary = skygraph::summarizeRuns(sweep_.toStdString(), sweep);
    const SweepFigure figure(sweep, summary);
    QCOMPARE(figure.title(), QString("Figure 9.1: made-up curves"));
    const double s = SweepFigure::kPngScale;
    const auto at = [&](int condition, double episode, double value) {
      QCPGraph* g = figure.curve(condition);
      return QPoint(static_cast<int>(std::lround(g->keyAxis()->coordToPixel(episode) * s)),
                    static_cast<int>(std::lround(g->valueAxis()->coordToPixel(value) * s)));
    };
    // 95% half-widths: t(2) = 4.303 times the standard error.
    const double half_high = 4.303 * 0.1 / std::sqrt(3.0), half_low = 4.303 * 0.05 / std::sqrt(3.0);
    QVERIFY(std::abs(summary.conditions[0].episodes[50].half - half_high) < 1e-3);
    for (int c = 0; c < 2; ++c) {
      const QColor color = figure.curve(c)->pen().color();
      const double mean = c == 0 ? 0.8 : -0.5, half = c == 0 ? half_high : half_low;
      // The line: its color at the mean (dashed, so somewhere along a short stretch).
      bool line = false;
      for (double e = 30; e <= 36 && !line; e += 0.5) {
        const QPoint p = at(c, e, mean);
        line = anyNear(png, p.x(), p.y(), 1, color, 40);
      }
      QVERIFY2(line,
               qPrintable(QString("condition %1: no line of %2 at its mean (pixel %3 at %4,%5)")
                              .arg(c)
                              .arg(color.name())
                              .arg(QColor(png.pixel(at(c, 33, mean))).name())
                              .arg(at(c, 33, mean).x())
                              .arg(at(c, 33, mean).y())));
      // The band: tinted between the line and the interval's edge, above and below.
      const QColor tint = overWhite(color, figure.bandHigh(c)->brush().color().alpha());
      for (double v : {mean + half * 0.6, mean - half * 0.6}) {
        const QPoint p = at(c, 33.3, v);
        QVERIFY2(anyNear(png, p.x(), p.y(), 2, tint, 6),
                 qPrintable(QString("condition %1: no band at %2 (pixel %3)")
                                .arg(c)
                                .arg(v)
                                .arg(QColor(png.pixel(p)).name())));
      }
      // Beyond the band's edge: white paper.
      const QPoint out = at(c, 33.3, mean + (c == 0 ? -1 : 1) * half * 1.3);
      QVERIFY2(anyNear(png, out.x(), out.y(), 2, Qt::white, 0),
               qPrintable(QString("condition %1: tinted past its band").arg(c)));
    }
    // Between the two conditions: nothing drawn.
    const QPoint gap = at(0, 66.6, 0.15);
    QVERIFY(anyNear(png, gap.x(), gap.y(), 2, Qt::white, 0));

    QFile svg(stem + ".svg");
    QVERIFY(svg.open(QIODevice::ReadOnly));
    const QString text = svg.readAll();
    QVERIFY(text.contains("<title>Figure 9.1: made-up curves</title>"));
    // Each curve a polyline stroked in its color, each band a path filled in it, translucent.
    for (int c = 0; c < 2; ++c) {
      const QString name = figure.curve(c)->pen().color().name();
      QVERIFY2(text.contains(QRegularExpression("<g fill=\"none\" stroke=\"" + name +
                                                "\"[^>]*>\\s*<polyline")),
               qPrintable("no curve in " + name));
      QVERIFY2(text.contains(QRegularExpression("<g fill=\"" + name +
                                                "\" fill-opacity=\"0.18[^>]*>\\s*<path")),
               qPrintable("no band in " + name));
    }
    QVERIFY(text.contains("high (3 runs)") && text.contains("low (3 runs)"));
    QVERIFY(text.contains("shaded: 95% interval of the mean (Student&apos;s t)") ||
            text.contains("shaded: 95% interval of the mean (Student's t)"));

    // --format png writes the PNG only.
    QVERIFY(plot({sweep_, "--out", stem + "-only", "--format", "png"}, tmp_.path()).code == 0);
    QVERIFY(QFile::exists(stem + "-only.png") && !QFile::exists(stem + "-only.svg"));

    // A panel: --conditions draws those alone, --title names it.
    const Result panel = plot({sweep_, "--out", stem + "-low", "--format", "svg", "--conditions",
                               "low", "--title", "(b) the low one"},
                              tmp_.path());
    QVERIFY2(panel.code == 0, qPrintable(panel.err));
    QVERIFY2(panel.out.contains("(1 conditions, 3 runs)"), qPrintable(panel.out));
    QFile low(stem + "-low.svg");
    QVERIFY(low.open(QIODevice::ReadOnly));
    const QString low_text = low.readAll();
    QVERIFY(low_text.contains("<title>(b) the low one</title>"));
    QVERIFY(low_text.contains("low (3 runs)") && !low_text.contains("high (3 runs)"));
    const Result unknown = plot({sweep_, "--conditions", "low,middle"}, tmp_.path());
    QCOMPARE(unknown.code, 2);
    QVERIFY2(unknown.err.contains("--conditions: the sweep has no condition 'middle' (it has high, low)"),
             qPrintable(unknown.err));
  }

  void badInputIsNamedWithExit2() {
    Result r = plot({tmp_.path()}, tmp_.path());
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains(tmp_.path() + " has no sweep.json: it is not a sweep directory"),
             qPrintable(r.err));
    r = plot({sweep_, "--out", tmp_.path() + "/no/such/folder/figure"}, tmp_.path());
    QCOMPARE(r.code, 2);
    QVERIFY2(
        r.err.contains("cannot write the figure") && r.err.contains("no/such/folder/figure.png"),
        qPrintable(r.err));
    r = plot({sweep_, "--format", "pdf"}, tmp_.path());
    QCOMPARE(r.code, 2);
    QVERIFY(r.err.contains("--format takes png, svg or png,svg"));
    QCOMPARE(plot({}, tmp_.path()).code, 2);
  }
};

QTEST_MAIN(SweepFigureTest)
#include "sweep_figure_test.moc"
