#include "engine/sweep/sweep_report.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <iostream>
#include <sstream>

#include "engine/run/atomic_file.h"
#include "engine/sweep/sweep_directory.h"
#include "engine/sweep/sweep_summary.h"

namespace skygraph {

namespace fs = std::filesystem;

namespace {

struct Entry {
  fs::path dir;
  Sweep sweep;
  SweepSummary summary;
  std::string png;     // file name beside the page
  std::string figure;  // what became of the PNG: empty when drawn, else why not
};

struct Page {
  std::string figure;  // the thesis figure, or empty for a sweep that names none
  std::string stem;    // figure-4.4
  std::vector<Entry> entries;
};

std::string fileSafe(const std::string& s) {
  std::string r;
  for (char c : s)
    r += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';
  return r;
}

// Runs `binary args` and waits; its stderr comes back in `messages`. -1 when it cannot start.
int runProgram(const fs::path& binary, const std::vector<std::string>& args,
               std::string& messages) {
  int pipe_fd[2];
  if (pipe2(pipe_fd, O_CLOEXEC) != 0) return -1;
  std::vector<std::string> all = {binary.filename().string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0) {
      dup2(null, 0);
      dup2(null, 1);
    }
    dup2(pipe_fd[1], 2);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  ::close(pipe_fd[1]);
  if (pid < 0) {
    ::close(pipe_fd[0]);
    return -1;
  }
  char buf[4096];
  for (ssize_t n; (n = ::read(pipe_fd[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    messages.append(buf, static_cast<size_t>(n));
  }
  ::close(pipe_fd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string claimCount(const std::vector<Entry>& entries) {
  size_t holding = 0, all = 0;
  for (const Entry& e : entries)
    for (const ClaimVerdict& v : e.summary.claims) {
      ++all;
      holding += v.holds;
    }
  return all ? std::to_string(holding) + " of " + std::to_string(all) + " hold" : "no claims";
}

void writeEntry(std::ostream& md, const Entry& e, bool own_heading) {
  const Sweep& s = e.sweep;
  const SweepSummary& sum = e.summary;
  if (own_heading) md << "## " << sweepTitle(s) << "\n\n";
  if (!s.description.empty()) md << s.description << "\n\n";
  const size_t runs = s.conditions.size() * s.seeds.size();
  size_t complete = runs;
  for (const ConditionSummary& c : sum.conditions) complete -= c.seeds_incomplete.size();
  md << "Sweep directory `" << fs::absolute(e.dir).lexically_normal().string()
     << "`: " << s.conditions.size() << " conditions × " << s.seeds.size() << " seeds, "
     << s.episodes << " episodes per run; ";
  if (s.filter_episodes > 0)
    md << "curves low-pass filtered with a time constant of " << s.filter_episodes
       << " episodes.\n\n";
  else
    md << "curves not filtered.\n\n";
  if (!sum.complete()) {
    md << "**Incomplete:** " << complete << " of " << runs << " runs have all " << s.episodes
       << " episodes; the numbers below are of what is there. Missing or short:";
    for (const ConditionSummary& c : sum.conditions) {
      if (c.seeds_incomplete.empty()) continue;
      md << " " << c.id << " seed" << (c.seeds_incomplete.size() > 1 ? "s" : "");
      for (size_t i = 0; i < c.seeds_incomplete.size(); ++i)
        md << (i ? ", " : " ") << c.seeds_incomplete[i];
      md << ";";
    }
    md << " run `skygraph-run sweep` on its file again to finish them.\n\n";
  }
  if (e.figure.empty())
    md << "![" << sweepTitle(s) << "](" << e.png << ")\n\n"
       << "*Mean return per episode over each condition's seeds; the band is the 95% interval "
          "of the mean (Student's t).*\n\n";
  else
    md << "**No figure:** " << e.figure << "\n\n";

  if (!sum.claims.empty()) {
    md << "### Claims\n\n";
    for (const ClaimVerdict& v : sum.claims)
      md << "- **" << (v.holds ? "holds" : "does not hold") << "**: " << v.claim.text << "\n"
         << "  - Thesis: \"" << v.claim.thesis << "\"\n"
         << "  - Measured: " << v.numbers << "\n";
    md << "\n";
  }
  md << "### Window means\n\n" << windowMeansTable(s, sum);
  md << "\nA window mean is the mean over seeds of each seed's mean return in the window, ± the "
        "half-width of its 95% interval (Student's t), with the number of seeds in brackets.\n\n";
  if (!sum.failures.empty()) {
    md << "### Failed runs\n\n";
    for (const Json& f : sum.failures)
      md << "- " << f.value("condition", std::string()) << " seed " << f.value("seed", 0) << ": "
         << f.value("error", std::string()) << "\n";
    md << "\n";
  }
}

}  // namespace

int writeSweepReport(const ReportOptions& o, std::ostream& out, std::ostream& err) {
  // Every directory is read before anything is written: bad input leaves no half report.
  std::vector<Page> pages;
  bool bad = false;
  for (const fs::path& dir : o.sweep_dirs) {
    Entry e;
    e.dir = dir;
    if (const std::string why = readSweepDirectory(dir, e.sweep); !why.empty()) {
      err << "error: " << why << "\n";
      bad = true;
      continue;
    }
    e.summary = summarizeRuns(dir, e.sweep);
    const std::string stem =
        e.sweep.figure.empty()
            ? "sweep-" + fileSafe(fs::absolute(dir).lexically_normal().filename().string())
            : "figure-" + fileSafe(e.sweep.figure);
    auto it =
        std::find_if(pages.begin(), pages.end(), [&](const Page& p) { return p.stem == stem; });
    if (it == pages.end()) {
      pages.push_back({e.sweep.figure, stem, {}});
      it = std::prev(pages.end());
    }
    it->entries.push_back(std::move(e));
  }
  if (bad) {
    err << "nothing written: every DIR must be a sweep directory (skygraph-run sweep makes one)\n";
    return 2;
  }
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (!fs::is_directory(o.out_dir)) {
    err << "error: cannot make the report directory " << o.out_dir.string() << ": "
        << (ec ? ec.message() : "a file is in the way") << "\n";
    return 3;
  }

  const bool have_plot = access(o.plot_binary.c_str(), X_OK) == 0;
  if (!have_plot)
    err << "warning: " << o.plot_binary.string()
        << " is missing: the report is written without its figures (skygraph-plot is built "
           "with the app, SKYGRAPH_BUILD_APP=ON)\n";
  bool figures_missing = false, all_hold = true, complete = true;
  for (Page& p : pages) {
    for (size_t i = 0; i < p.entries.size(); ++i) {
      Entry& e = p.entries[i];
      const std::string stem = p.entries.size() > 1 ? p.stem + "-" + std::to_string(i + 1) : p.stem;
      e.png = stem + ".png";
      for (const ClaimVerdict& v : e.summary.claims) all_hold &= v.holds;
      complete &= e.summary.complete();
      if (!have_plot) {
        e.figure = "skygraph-plot was not found beside skygraph-run (" + o.plot_binary.string() +
                   "); it is built with the app. Then run the report again.";
      } else {
        std::string messages;
        const int code = runProgram(
            o.plot_binary,
            {e.dir.string(), "--out", (o.out_dir / stem).string(), "--format", "png"}, messages);
        if (code != 0) {
          while (!messages.empty() && messages.back() == '\n') messages.pop_back();
          e.figure =
              "skygraph-plot failed (exit " + std::to_string(code) + ")" +
              (messages.empty() ? std::string() : ": " + messages.substr(messages.rfind('\n') + 1));
          err << "error: figure of " << e.dir.string() << ": " << e.figure << "\n";
        }
      }
      figures_missing |= !e.figure.empty();
    }
    std::ostringstream md;
    md << "# " << (p.figure.empty() ? sweepTitle(p.entries.front().sweep) : "Figure " + p.figure)
       << "\n\n";
    md << "[Index](index.md)\n\n";
    const bool own_heading = p.entries.size() > 1 || !p.figure.empty();
    for (const Entry& e : p.entries) writeEntry(md, e, own_heading);
    if (const std::string e = writeFileAtomically(o.out_dir / (p.stem + ".md"), md.str());
        !e.empty()) {
      err << "error: " << e << "\n";
      return 3;
    }
  }

  std::ostringstream index;
  index << "# Reproduction report\n\n"
        << "One page per thesis figure, written by `skygraph-run report` from "
        << o.sweep_dirs.size() << (o.sweep_dirs.size() == 1 ? " sweep" : " sweeps") << ".\n\n"
        << "| figure | sweeps | claims | runs |\n|---|---|---|---|\n";
  for (const Page& p : pages) {
    bool page_complete = true;
    std::string names;
    for (const Entry& e : p.entries) {
      page_complete &= e.summary.complete();
      names += (names.empty() ? "" : "; ") + e.sweep.name;
    }
    index << "| [" << (p.figure.empty() ? p.stem : "Figure " + p.figure) << "](" << p.stem
          << ".md) | " << names << " | " << claimCount(p.entries) << " | "
          << (page_complete ? "complete" : "**incomplete**") << " |\n";
  }
  if (const std::string e = writeFileAtomically(o.out_dir / "index.md", index.str()); !e.empty()) {
    err << "error: " << e << "\n";
    return 3;
  }
  out << "report of " << o.sweep_dirs.size() << (o.sweep_dirs.size() == 1 ? " sweep" : " sweeps")
      << " on " << pages.size() << (pages.size() == 1 ? " page" : " pages") << " in "
      << (o.out_dir / "index.md").string() << (complete ? "" : " (some sweeps are incomplete)")
      << (figures_missing ? " (some figures are missing)" : "") << "\n";
  if (figures_missing) return 3;
  return all_hold && complete ? 0 : 1;
}

}  // namespace skygraph
