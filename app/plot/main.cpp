// skygraph-plot: a sweep's learning curves as a figure for a paper, PNG and SVG.
//   skygraph-plot DIR [--out FILE_STEM] [--format png,svg] [--conditions A,B,...] [--title T]
// Reads the runs of the sweep directory DIR as `skygraph-run summarize` does (in this process,
// so the figure is never older than the runs) and writes FILE_STEM.png and FILE_STEM.svg
// (default FILE_STEM: DIR/summary/figure). Needs no display. Exit 0, or 2 on bad input: no
// sweep in DIR, a sweep without episodes, an output that cannot be written.
#include <QApplication>
#include <QStringList>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/plots/sweep_figure.h"
#include "engine/run/atomic_file.h"
#include "engine/sweep/sweep_directory.h"
#include "engine/sweep/sweep_summary.h"

namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "usage: skygraph-plot DIR [--out FILE_STEM] [--format png,svg] [--conditions A,B,...]\n"
    "                         [--title TEXT]\n"
    "  Draws the learning curves of the sweep in DIR: per condition the mean return per\n"
    "  episode over its seeds, low-pass filtered as the sweep file says, with the 95% interval\n"
    "  of the mean as a band. Writes FILE_STEM.png and/or FILE_STEM.svg (default FILE_STEM:\n"
    "  DIR/summary/figure). --conditions draws only those, in that order (a thesis figure's\n"
    "  panel); --title replaces the sweep's name. Exit 0, or 2 on bad input.\n";

constexpr int kExitBadInput = 2;

int fail(const std::string& message) {
  std::cerr << "skygraph-plot: " << message << "\n";
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string dir, stem, formats = "png,svg", only, title;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (a == "--out" || a == "--format" || a == "--conditions" || a == "--title") {
      if (i + 1 >= args.size()) return fail(a + " needs a value\n\n" + kUsage);
      (a == "--out" ? stem : a == "--format" ? formats : a == "--conditions" ? only : title) =
          args[++i];
    } else if (a.rfind("--", 0) == 0) {
      return fail("unknown option '" + a + "'\n\n" + kUsage);
    } else if (dir.empty()) {
      dir = a;
    } else {
      return fail(std::string("one sweep DIR only\n\n") + kUsage);
    }
  }
  if (dir.empty()) return fail(std::string("no sweep DIR given\n\n") + kUsage);
  bool png = false, svg = false;
  for (const QString& f : QString::fromStdString(formats).split(',')) {
    if (f == "png")
      png = true;
    else if (f == "svg")
      svg = true;
    else
      return fail("--format takes png, svg or png,svg, not '" + formats + "'");
  }

  skygraph::Sweep sweep;
  if (const std::string e = skygraph::readSweepDirectory(dir, sweep); !e.empty()) return fail(e);
  skygraph::SweepSummary summary = skygraph::summarizeRuns(dir, sweep);
  if (!only.empty()) {
    // The panel: those conditions, in the order given; the summary is kept in step.
    std::vector<skygraph::SweepCondition> conditions;
    std::vector<skygraph::ConditionSummary> summaries;
    for (const QString& id : QString::fromStdString(only).split(',')) {
      size_t k = 0;
      while (k < sweep.conditions.size() && sweep.conditions[k].id != id.toStdString()) ++k;
      if (k == sweep.conditions.size()) {
        std::string known;
        for (const auto& c : sweep.conditions) known += (known.empty() ? "" : ", ") + c.id;
        return fail("--conditions: the sweep has no condition '" + id.toStdString() +
                    "' (it has " + known + ")");
      }
      conditions.push_back(sweep.conditions[k]);
      summaries.push_back(summary.conditions[k]);
    }
    sweep.conditions = std::move(conditions);
    summary.conditions = std::move(summaries);
  }
  if (!title.empty()) {
    sweep.name = title;
    sweep.figure.clear();
  }
  if (summary.runsBegun() == 0)
    return fail(dir + ": no run of the sweep '" + sweep.name +
                "' has finished an episode yet (0 of " +
                std::to_string(sweep.conditions.size() * sweep.seeds.size()) +
                " runs begun): nothing to plot");
  if (stem.empty()) {
    std::error_code ec;
    fs::create_directories(fs::path(dir) / "summary", ec);
    stem = (fs::path(dir) / "summary" / "figure").string();
  }

  // It never shows a window: no display is needed, whatever the environment says.
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  const skygraph::app::SweepFigure figure(sweep, summary);
  std::vector<std::string> written;
  for (const auto& [wanted, ext] : {std::pair{png, ".png"}, std::pair{svg, ".svg"}}) {
    if (!wanted) continue;
    const QByteArray bytes = std::string(ext) == ".png" ? figure.png() : figure.svg();
    if (bytes.isEmpty()) return fail(std::string("cannot draw the ") + (ext + 1) + " figure");
    const std::string path = stem + ext;
    if (const std::string e = skygraph::writeFileAtomically(
            path, std::string_view(bytes.constData(), static_cast<size_t>(bytes.size())));
        !e.empty())
      return fail("cannot write the figure: " + e);
    written.push_back(path);
  }
  std::cout << "wrote";
  for (const std::string& w : written) std::cout << " " << w;
  std::cout << " (" << summary.conditions.size() << " conditions, " << summary.runsBegun()
            << " runs)\n";
  return 0;
}
