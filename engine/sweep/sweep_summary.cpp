#include "engine/sweep/sweep_summary.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include "engine/file/input_file.h"
#include "engine/run/atomic_file.h"
#include "engine/run/episodes_csv.h"
#include "engine/run/run_recorder.h"
#include "engine/sweep/sweep_directory.h"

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

SeedStat seedStat(const std::vector<double>& v) {
  SeedStat s;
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

std::string summaryNumber(double v) {
  std::ostringstream os;
  os << std::setprecision(4) << v;
  return os.str();
}

long learningSpeed(const std::vector<double>& filtered, double fraction) {
  const long n = static_cast<long>(filtered.size());
  if (n == 0 || !(filtered.back() > 0)) return n;
  const double bar = fraction * filtered.back();
  long e = n;
  while (e > 0 && filtered[static_cast<size_t>(e - 1)] >= bar) --e;
  return e;
}

bool SweepSummary::complete() const {
  return std::all_of(conditions.begin(), conditions.end(),
                     [](const ConditionSummary& c) { return c.seeds_incomplete.empty(); });
}

std::size_t SweepSummary::runsBegun() const {
  std::size_t n = 0;
  for (const ConditionSummary& c : conditions) n += c.runs_begun;
  return n;
}

namespace {

// Each seed's mean over episodes first..last, for seeds that ran that far.
SeedStat windowStat(const std::vector<std::vector<double>>& seeds, long first, long last) {
  std::vector<double> means;
  for (const auto& r : seeds) {
    if (static_cast<long>(r.size()) <= last) continue;
    double m = 0;
    for (long e = first; e <= last; ++e) m += r[static_cast<size_t>(e)];
    means.push_back(m / static_cast<double>(last - first + 1));
  }
  return seedStat(means);
}

// Counts the warnings a run's events.jsonl holds into `cs`.
void countWarnings(const fs::path& run, std::uint64_t seed, ConditionSummary& cs) {
  std::ifstream events(run / "events.jsonl");
  std::string line;
  std::size_t here = 0;
  while (std::getline(events, line)) {
    if (line.find("\"warning\"") == std::string::npos) continue;  // most lines: no parse
    const Json e = Json::parse(line, nullptr, false);
    if (!e.is_object() || e.value("type", std::string()) != "warning") continue;
    if (cs.first_warning.empty()) {
      cs.first_warning = "seed " + std::to_string(seed);
      if (e.contains("episode") && e["episode"].is_number_integer())
        cs.first_warning += ", episode " + std::to_string(e["episode"].get<long>());
      if (e.contains("module") && e["module"].is_string())
        cs.first_warning += ", " + e["module"].get<std::string>();
      cs.first_warning += ": " + e.value("message", std::string());
    }
    ++here;
  }
  cs.warnings += here;
  cs.runs_warned += here > 0;
}

// The speed of the runs' filtered mean curve, and its bootstrap interval over the runs.
LearningSpeed speedOf(const std::vector<std::vector<double>>& seeds, const Sweep& s) {
  std::vector<const std::vector<double>*> whole;
  for (const auto& r : seeds)
    if (static_cast<long>(r.size()) >= s.episodes) whole.push_back(&r);
  LearningSpeed out;
  out.runs = whole.size();
  if (whole.empty()) return out;
  const auto n = static_cast<size_t>(s.episodes);
  std::vector<double> mean(n);
  auto speedOfPick = [&](const std::vector<size_t>& pick) {
    std::fill(mean.begin(), mean.end(), 0.0);
    for (size_t k : pick)
      for (size_t e = 0; e < n; ++e) mean[e] += (*whole[k])[e];
    for (double& m : mean) m /= static_cast<double>(pick.size());
    return static_cast<double>(learningSpeed(lowPass(mean, s.filter_episodes), s.speed_fraction));
  };
  std::vector<size_t> pick(whole.size());
  for (size_t k = 0; k < pick.size(); ++k) pick[k] = k;
  out.episode = speedOfPick(pick);
  std::mt19937_64 gen(1);
  std::uniform_int_distribution<size_t> any(0, whole.size() - 1);
  std::vector<double> boot;
  for (int b = 0; b < 1000; ++b) {
    for (size_t& k : pick) k = any(gen);
    boot.push_back(speedOfPick(pick));
  }
  std::sort(boot.begin(), boot.end());
  out.low = boot[25];
  out.high = boot[974];
  return out;
}

std::string describedSpeed(const std::string& condition, const LearningSpeed& v) {
  return condition + " " + summaryNumber(v.episode) + " [" + summaryNumber(v.low) + ", " +
         summaryNumber(v.high) + "] (" + std::to_string(v.runs) + " runs)";
}

std::string described(const std::string& condition, const SeedStat& s) {
  return condition + " " + summaryNumber(s.mean) + " ± " + summaryNumber(s.half) + " (" +
         std::to_string(s.n) + " seeds)";
}

}  // namespace

SweepSummary summarizeRuns(const fs::path& dir, const Sweep& s) {
  SweepSummary summary;
  std::map<std::string, std::vector<std::vector<double>>> by_condition;
  std::map<std::string, LearningSpeed> speeds_;
  for (const SweepCondition& c : s.conditions) {
    ConditionSummary cs;
    cs.id = c.id;
    auto& seeds = by_condition[c.id];
    for (std::uint64_t seed : s.seeds) {
      std::vector<double> r = episodeReturns(runPath(dir, c, seed));
      countWarnings(runPath(dir, c, seed), seed, cs);
      if (static_cast<long>(r.size()) < s.episodes) cs.seeds_incomplete.push_back(seed);
      if (static_cast<long>(r.size()) > s.episodes) r.resize(static_cast<size_t>(s.episodes));
      if (!r.empty()) seeds.push_back(std::move(r));
    }
    cs.runs_begun = seeds.size();
    // Per episode, over the seeds that reached it.
    for (long e = 0; e < s.episodes; ++e) {
      std::vector<double> v;
      for (const auto& r : seeds)
        if (static_cast<long>(r.size()) > e) v.push_back(r[static_cast<size_t>(e)]);
      if (v.empty()) break;
      cs.episodes.push_back(seedStat(v));
    }
    std::vector<double> means;
    for (const SeedStat& st : cs.episodes) means.push_back(st.mean);
    cs.filtered = lowPass(means, s.filter_episodes);
    for (const auto& [a, b] : s.windows) cs.windows.push_back({a, b, windowStat(seeds, a, b)});
    if (s.speed_fraction > 0) {
      cs.speed = speedOf(seeds, s);
      speeds_[c.id] = cs.speed;
    }
    summary.conditions.push_back(std::move(cs));
  }
  for (const SweepClaim& c : s.claims) {
    if (c.kind == SweepClaim::Kind::Faster) {
      const LearningSpeed a = speeds_[c.condition], b = speeds_[c.other];
      ClaimVerdict v{c, a.runs && b.runs && a.episode < b.episode,
                     "learning speed " + describedSpeed(c.condition, a) + " vs " +
                         describedSpeed(c.other, b) + " (the first episode from which the filtered "
                         "mean return stays at or above " + summaryNumber(s.speed_fraction) +
                         " of its final value, with its 95% bootstrap interval)"};
      summary.claims.push_back(std::move(v));
      continue;
    }
    const SeedStat a = windowStat(by_condition[c.condition], c.first, c.last);
    ClaimVerdict v{c, false, described(c.condition, a)};
    switch (c.kind) {
      case SweepClaim::Kind::Above:
      case SweepClaim::Kind::Below: {
        const SeedStat b = windowStat(by_condition[c.other], c.first, c.last);
        v.holds = a.n && b.n && (c.kind == SweepClaim::Kind::Above ? a.mean > b.mean : a.mean < b.mean);
        v.numbers += " vs " + described(c.other, b);
        break;
      }
      case SweepClaim::Kind::AtLeast:
        v.holds = a.n && a.mean >= c.value;
        v.numbers += " vs bound " + summaryNumber(c.value);
        break;
      case SweepClaim::Kind::AtMost:
        v.holds = a.n && a.mean <= c.value;
        v.numbers += " vs bound " + summaryNumber(c.value);
        break;
      case SweepClaim::Kind::Faster: break;  // above
    }
    v.numbers += ", episodes " + std::to_string(c.first) + "-" + std::to_string(c.last);
    summary.claims.push_back(std::move(v));
  }
  if (std::string t; readInputFile(dir / "failures.json", kMaxInputFileBytes, t).empty()) {
    const Json f = Json::parse(t, nullptr, false);
    if (f.is_array()) summary.failures = f;
  }
  return summary;
}

std::string windowMeansTable(const Sweep& s, const SweepSummary& summary) {
  std::ostringstream md;
  md << "| condition | seeds complete |";
  for (const auto& [a, b] : s.windows) md << " episodes " << a << "-" << b << " |";
  md << "\n|---|---|";
  for (size_t i = 0; i < s.windows.size(); ++i) md << "---|";
  md << "\n";
  for (const ConditionSummary& c : summary.conditions) {
    md << "| " << c.id << " | " << s.seeds.size() - c.seeds_incomplete.size() << " of "
       << s.seeds.size() << " |";
    for (const WindowMean& w : c.windows)
      md << " "
         << (w.stat.n ? summaryNumber(w.stat.mean) + " ± " + summaryNumber(w.stat.half) + " (" +
                            std::to_string(w.stat.n) + ")"
                      : std::string("-"))
         << " |";
    md << "\n";
  }
  return md.str();
}

int summarizeSweep(const fs::path& dir, std::ostream& out, std::ostream& err) {
  Sweep s;
  if (const std::string e = readSweepDirectory(dir, s); !e.empty()) {
    err << "error: " << e << "\n";
    return 2;
  }
  const SweepSummary summary = summarizeRuns(dir, s);
  std::error_code ec;
  fs::create_directories(dir / "summary", ec);
  Json conditions = Json::object();
  std::ostringstream md;
  md << "# " << s.name << "\n\n";
  if (!s.figure.empty()) md << "Thesis figure " << s.figure << ". ";
  md << s.description << "\n\n" << s.seeds.size() << " seeds, " << s.episodes
     << " episodes";
  if (s.filter_episodes > 0) md << "; curves low-pass filtered with a time constant of " << s.filter_episodes << " episodes";
  md << ".\n\n" << windowMeansTable(s, summary);
  for (const ConditionSummary& c : summary.conditions) {
    std::ostringstream csv;
    csv << "episode,mean,std,stderr,ci95_low,ci95_high,count,filtered\n";
    for (size_t e = 0; e < c.episodes.size(); ++e) {
      const SeedStat& st = c.episodes[e];
      csv << e << ',' << shortestNumber(st.mean) << ',' << shortestNumber(st.sd) << ','
          << shortestNumber(st.se) << ',' << shortestNumber(st.mean - st.half) << ','
          << shortestNumber(st.mean + st.half) << ',' << st.n << ','
          << shortestNumber(c.filtered[e]) << '\n';
    }
    writeFileAtomically(dir / "summary" / (c.id + ".csv"), csv.str());
    Json windows = Json::array();
    for (const WindowMean& w : c.windows)
      windows.push_back({{"first", w.first}, {"last", w.last}, {"mean", w.stat.mean},
                         {"ci95", w.stat.half}, {"seeds", w.stat.n}});
    conditions[c.id] = {{"seeds_incomplete", c.seeds_incomplete}, {"windows", windows},
                        {"warnings", c.warnings}, {"runs_warned", c.runs_warned}};
    if (s.speed_fraction > 0)
      conditions[c.id]["speed"] = {{"episode", c.speed.episode}, {"ci95_low", c.speed.low},
                                   {"ci95_high", c.speed.high}, {"runs", c.speed.runs}};
  }
  md << "\nWindow means are the mean over seeds of each seed's mean return in the window, ± the "
        "half-width of its 95% interval (Student's t), with the number of seeds in brackets.\n";
  if (s.speed_fraction > 0) {
    md << "\n## Learning speed\n\nThe first episode from which the mean return over the runs, "
          "low-pass filtered (time constant " << summaryNumber(s.filter_episodes) << "), stays at or "
          "above " << summaryNumber(s.speed_fraction) << " of its final value (" << s.episodes
       << " when that final value is not above 0), with the 95% interval of 1000 bootstrap "
          "resamples of the runs.\n\n| condition | learning speed (episode) | 95% interval | runs |\n"
          "|---|---|---|---|\n";
    for (const ConditionSummary& c : summary.conditions)
      md << "| " << c.id << " | " << summaryNumber(c.speed.episode) << " | "
         << summaryNumber(c.speed.low) << "-" << summaryNumber(c.speed.high) << " | " << c.speed.runs
         << " |\n";
  }
  md << "\n## Warnings\n\n";
  for (const ConditionSummary& c : summary.conditions) {
    md << "- " << c.id << ": ";
    if (c.warnings == 0)
      md << "none\n";
    else
      md << c.warnings << " in " << c.runs_warned << " of " << c.runs_begun << " runs; first: "
         << c.first_warning << "\n";
  }

  Json claims = Json::array();
  bool all_hold = true;
  if (!summary.claims.empty()) md << "\n## Claims\n\n";
  for (const ClaimVerdict& v : summary.claims) {
    all_hold &= v.holds;
    claims.push_back({{"text", v.claim.text}, {"thesis", v.claim.thesis}, {"holds", v.holds},
                      {"numbers", v.numbers}});
    md << "- **" << (v.holds ? "holds" : "does not hold") << "**: " << v.claim.text << " ("
       << v.numbers << "). Thesis: \"" << v.claim.thesis << "\"\n";
    out << (v.holds ? "holds: " : "does not hold: ") << v.claim.text << " (" << v.numbers << ")\n";
  }
  if (!summary.failures.empty()) {
    md << "\n## Failed runs\n\n";
    for (const Json& f : summary.failures)
      md << "- " << f.value("condition", std::string()) << " seed " << f.value("seed", 0)
         << ": " << f.value("error", std::string()) << "\n";
  }
  const Json result = {{"name", s.name},        {"figure", s.figure},
                       {"conditions", conditions}, {"claims", claims},
                       {"failures", summary.failures}};
  writeFileAtomically(dir / "summary" / "summary.json", result.dump(2) + "\n");
  writeFileAtomically(dir / "summary" / "summary.md", md.str());
  const bool missing = !summary.complete();
  out << "summary of " << s.conditions.size() << " conditions in " << (dir / "summary").string()
      << (missing ? " (some runs are not complete)" : "") << "\n";
  return all_hold && !missing ? 0 : 1;
}

}  // namespace skygraph
