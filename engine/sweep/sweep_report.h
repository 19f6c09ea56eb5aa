// The reproduction report of sweeps: one Markdown page per thesis figure (sweeps of the same
// figure share it) with each sweep's description, its claims in the thesis's words beside our
// numbers and verdicts, its window means, and its learning curves as a PNG, plus index.md.
// The engine draws nothing itself: the PNGs come from skygraph-plot, started as a program.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <vector>

namespace skygraph {

struct ReportOptions {
  std::vector<std::filesystem::path> sweep_dirs;
  std::filesystem::path out_dir;
  std::filesystem::path plot_binary;  // skygraph-plot; when missing, the pages say so
};

// Exit codes: 0 every claim holds, every sweep is complete and every figure drawn; 1 the report
// is written but a claim does not hold or a sweep is incomplete; 2 bad input (a directory that
// is no sweep: nothing is written); 3 the text is written but a figure is not (skygraph-plot
// missing or failing), or a file cannot be written.
int writeSweepReport(const ReportOptions& o, std::ostream& out, std::ostream& err);

}  // namespace skygraph
