#include "engine/sweep/sweep_summary.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "engine/file/input_file.h"
#include "engine/run/atomic_file.h"
#include "engine/run/episodes_csv.h"
#include "engine/run/run_recorder.h"
#include "engine/sweep/sweep_file.h"

namespace skygraph {

namespace fs = std::filesystem;

double t95(std::size_t df) {
  static const double kTable[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                  2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                  2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                  2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  if (df == 0) return 0;
  if (df <= 30) return kTable[df - 1];
  if (df <= 60) return 2.000 + (2.042 - 2.000) * (60.0 - df) / 30.0;
  return 1.96;
}

std::vector<double> lowPass(const std::vector<double>& x, double time_constant) {
  if (time_constant <= 0 || x.empty()) return x;
  const double a = 1 - std::exp(-1 / time_constant);
  std::vector<double> y(x.size());
  y[0] = x[0];
  for (size_t i = 1; i < x.size(); ++i) y[i] = y[i - 1] + a * (x[i] - y[i - 1]);
  return y;
}

namespace {

struct Stat {
  double mean = 0, sd = 0, se = 0, half = 0;  // half: of the 95% interval
  size_t n = 0;
};

Stat stat(const std::vector<double>& v) {
  Stat s;
  s.n = v.size();
  if (v.empty()) return s;
  for (double x : v) s.mean += x / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
    s.se = s.sd / std::sqrt(static_cast<double>(v.size()));
    s.half = t95(v.size() - 1) * s.se;
  }
  return s;
}

// Each seed's mean over episodes first..last, for seeds that ran that far.
Stat windowStat(const std::vector<std::vector<double>>& seeds, long first, long last) {
  std::vector<double> means;
  for (const auto& r : seeds) {
    if (static_cast<long>(r.size()) <= last) continue;
    double m = 0;
    for (long e = first; e <= last; ++e) m += r[static_cast<size_t>(e)];
    means.push_back(m / static_cast<double>(last - first + 1));
  }
  return stat(means);
}

std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(4) << v;
  return os.str();
}

}  // namespace

int summarizeSweep(const fs::path& dir, std::ostream& out, std::ostream& err) {
  std::string text;
  if (const std::string e = readInputFile(dir / "sweep.json", kMaxInputFileBytes, text); !e.empty()) {
    err << "error: " << (dir / "sweep.json").string() << ": " << e
        << " (is this a sweep directory? skygraph-run sweep writes one)\n";
    return 2;
  }
  const Json held = Json::parse(text, nullptr, false);
  Sweep s;
  Problems problems;
  if (!held.is_object() || !held.contains("source"))
    problems.push_back({(dir / "sweep.json").string(), {}, "not a sweep directory's sweep.json"});
  else
    problems = parseSweep(held["source"].dump(), (dir / "sweep.json").string(),
                          held.value("file", std::string(".")), s);
  if (!problems.empty()) {
    err << formatProblems(problems);
    return 2;
  }
  std::error_code ec;
  fs::create_directories(dir / "summary", ec);
  Json conditions = Json::object();
  std::map<std::string, std::vector<std::vector<double>>> by_condition;
  std::ostringstream md;
  md << "# " << s.name << "\n\n";
  if (!s.figure.empty()) md << "Thesis figure " << s.figure << ". ";
  md << s.description << "\n\n" << s.seeds.size() << " seeds, " << s.episodes
     << " episodes";
  if (s.filter_episodes > 0) md << "; curves low-pass filtered with a time constant of " << s.filter_episodes << " episodes";
  md << ".\n\n| condition | seeds complete |";
  for (const auto& [a, b] : s.windows) md << " episodes " << a << "-" << b << " |";
  md << "\n|---|---|";
  for (size_t i = 0; i < s.windows.size(); ++i) md << "---|";
  md << "\n";
  bool missing = false;
  for (const SweepCondition& c : s.conditions) {
    auto& seeds = by_condition[c.id];
    Json absent = Json::array();
    for (std::uint64_t seed : s.seeds) {
      std::vector<double> r = episodeReturns(runPath(dir, c, seed));
      if (static_cast<long>(r.size()) < s.episodes) absent.push_back(seed);
      if (!r.empty()) seeds.push_back(std::move(r));
    }
    missing |= !absent.empty();
    // Per episode, over the seeds that reached it.
    std::ostringstream csv;
    csv << "episode,mean,std,stderr,ci95_low,ci95_high,count,filtered\n";
    std::vector<Stat> per;
    for (long e = 0; e < s.episodes; ++e) {
      std::vector<double> v;
      for (const auto& r : seeds)
        if (static_cast<long>(r.size()) > e) v.push_back(r[static_cast<size_t>(e)]);
      if (v.empty()) break;
      per.push_back(stat(v));
    }
    std::vector<double> means;
    for (const Stat& st : per) means.push_back(st.mean);
    const std::vector<double> filtered = lowPass(means, s.filter_episodes);
    for (size_t e = 0; e < per.size(); ++e)
      csv << e << ',' << shortestNumber(per[e].mean) << ',' << shortestNumber(per[e].sd) << ','
          << shortestNumber(per[e].se) << ',' << shortestNumber(per[e].mean - per[e].half) << ','
          << shortestNumber(per[e].mean + per[e].half) << ',' << per[e].n << ','
          << shortestNumber(filtered[e]) << '\n';
    writeFileAtomically(dir / "summary" / (c.id + ".csv"), csv.str());
    Json windows = Json::array();
    md << "| " << c.id << " | " << s.seeds.size() - absent.size() << " of " << s.seeds.size() << " |";
    for (const auto& [a, b] : s.windows) {
      const Stat w = windowStat(seeds, a, b);
      windows.push_back({{"first", a}, {"last", b}, {"mean", w.mean}, {"ci95", w.half}, {"seeds", w.n}});
      md << " " << (w.n ? num(w.mean) + " ± " + num(w.half) : std::string("-")) << " |";
    }
    md << "\n";
    conditions[c.id] = {{"seeds_incomplete", absent}, {"windows", windows}};
  }
  md << "\nWindow means are the mean over seeds of each seed's mean return in the window, ± the "
        "half-width of its 95% interval (Student's t).\n";

  Json claims = Json::array();
  bool all_hold = true;
  if (!s.claims.empty()) md << "\n## Claims\n\n";
  for (const SweepClaim& c : s.claims) {
    const Stat a = windowStat(by_condition[c.condition], c.first, c.last);
    Stat b;
    bool holds = false;
    std::string numbers = c.condition + " " + num(a.mean) + " ± " + num(a.half) + " (" +
                          std::to_string(a.n) + " seeds)";
    switch (c.kind) {
      case SweepClaim::Kind::Above:
      case SweepClaim::Kind::Below:
        b = windowStat(by_condition[c.other], c.first, c.last);
        holds = a.n && b.n && (c.kind == SweepClaim::Kind::Above ? a.mean > b.mean : a.mean < b.mean);
        numbers += " vs " + c.other + " " +
                   num(b.mean) + " ± " + num(b.half) + " (" + std::to_string(b.n) + " seeds)";
        break;
      case SweepClaim::Kind::AtLeast: holds = a.n && a.mean >= c.value; numbers += " vs bound " + num(c.value); break;
      case SweepClaim::Kind::AtMost: holds = a.n && a.mean <= c.value; numbers += " vs bound " + num(c.value); break;
    }
    numbers += ", episodes " + std::to_string(c.first) + "-" + std::to_string(c.last);
    all_hold &= holds;
    claims.push_back({{"text", c.text}, {"thesis", c.thesis}, {"holds", holds}, {"numbers", numbers}});
    md << "- **" << (holds ? "holds" : "does not hold") << "**: " << c.text << " (" << numbers
       << "). Thesis: \"" << c.thesis << "\"\n";
    out << (holds ? "holds: " : "does not hold: ") << c.text << " (" << numbers << ")\n";
  }
  Json failures = Json::array();
  if (std::string t; readInputFile(dir / "failures.json", kMaxInputFileBytes, t).empty()) {
    const Json f = Json::parse(t, nullptr, false);
    if (f.is_array()) failures = f;
  }
  if (!failures.empty()) {
    md << "\n## Failed runs\n\n";
    for (const Json& f : failures)
      md << "- " << f.value("condition", std::string()) << " seed " << f.value("seed", 0)
         << ": " << f.value("error", std::string()) << "\n";
  }
  const Json summary = {{"name", s.name},        {"figure", s.figure},
                        {"conditions", conditions}, {"claims", claims},
                        {"failures", failures}};
  writeFileAtomically(dir / "summary" / "summary.json", summary.dump(2) + "\n");
  writeFileAtomically(dir / "summary" / "summary.md", md.str());
  out << "summary of " << s.conditions.size() << " conditions in " << (dir / "summary").string()
      << (missing ? " (some runs are not complete)" : "") << "\n";
  return all_hold && !missing ? 0 : 1;
}

}  // namespace skygraph
