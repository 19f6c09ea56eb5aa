#include "engine/sweep/sweep_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "engine/file/input_file.h"
#include "engine/run/atomic_file.h"
#include "engine/run/runner.h"

namespace skygraph {

namespace fs = std::filesystem;

fs::path sweepDirectory(const fs::path& file, const fs::path& out_dir) {
  return out_dir.empty() ? fs::path("sweeps") / fs::path(file).stem().stem() : out_dir;
}

int takeSweepDirectory(const fs::path& dir, const fs::path& file, const Sweep& s, bool shared,
                       std::string& error) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) {
    error = "cannot make the sweep directory " + dir.string() + ": " + ec.message();
    return -1;
  }
  const int lock = ::open((dir / "sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock < 0 || flock(lock, (shared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
    error = "another sweep is running in " + dir.string() + " (it holds sweep.lock)";
    if (lock >= 0) ::close(lock);
    return -1;
  }
  const Json plan = sweepPlan(s);
  std::string text;
  if (fs::exists(dir / "sweep.json")) {
    const std::string e = readInputFile(dir / "sweep.json", kMaxInputFileBytes, text);
    const Json held = e.empty() ? Json::parse(text, nullptr, false) : Json();
    if (!held.is_object() || !held.contains("plan")) {
      error = (dir / "sweep.json").string() + " cannot be read" + (e.empty() ? "" : ": " + e);
    } else if (held["plan"] != plan) {
      error = dir.string() + " holds another sweep ('" + held.value("name", std::string("?")) +
              "', from " + held.value("file", std::string("?")) +
              "): its conditions, seeds or episodes differ; choose another --out";
    } else if (held["source"] != s.source) {
      // The same runs, with revised claims, windows or name: the summary follows the file.
      Json updated = held;
      updated["name"] = s.name;
      updated["file"] = fs::absolute(file).string();
      updated["source"] = s.source;
      error = writeFileAtomically(dir / "sweep.json", updated.dump(2) + "\n");
    }
  } else {
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().filename() != "sweep.lock") {
        error = dir.string() + " is not empty and holds no sweep (it has '" +
                e.path().filename().string() + "'); choose a new or an empty folder for --out";
        break;
      }
    if (error.empty()) {
      const Json held = {{"skygraph_sweep_dir", 1}, {"name", s.name},
                         {"file", fs::absolute(file).string()}, {"plan", plan},
                         {"source", s.source}};
      error = writeFileAtomically(dir / "sweep.json", held.dump(2) + "\n");
    }
  }
  if (!error.empty()) {
    ::close(lock);
    return -1;
  }
  return lock;
}

long newestCheckpoint(const fs::path& dir) {
  long best = -1;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints", ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() == 21 && n.rfind("episode-", 0) == 0 && n.substr(16) == ".json")
      best = std::max(best, std::strtol(n.c_str() + 8, nullptr, 10));
  }
  return best;
}

// The last row's episode + 1, read from the file's tail: it is read once a second for each
// run that goes on.
long rowsWritten(const fs::path& dir) {
  std::ifstream in(dir / "episodes.csv", std::ios::binary | std::ios::ate);
  const std::streamoff size = in.tellg();
  if (size <= 0) return 0;
  const std::streamoff from = std::max<std::streamoff>(0, size - 256);
  std::string tail(static_cast<size_t>(size - from), '\0');
  in.seekg(from);
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  if (!tail.empty() && tail.back() == '\n') tail.pop_back();
  const std::string last = tail.substr(tail.rfind('\n') + 1);
  return std::isdigit(static_cast<unsigned char>(last[0])) ? std::atol(last.c_str()) + 1 : 0;
}

std::vector<std::string> newRunArguments(const Sweep& s, const SweepCondition& c,
                                         std::uint64_t seed, const fs::path& run_dir) {
  std::vector<std::string> a = {"run",         c.graph.string(),
                                "--seed",      std::to_string(seed),
                                "--episodes",  std::to_string(s.episodes),
                                "--out",       run_dir.string(),
                                "--checkpoint-every", std::to_string(s.checkpoint_every)};
  for (const auto& [k, v] : c.sets) {
    a.push_back("--set");
    a.push_back(k + "=" + v);
  }
  return a;
}

std::string lastErrorLine(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty() && line.rfind("  ", 0) != 0) last = line;
  return last;
}

SweepStatus::SweepStatus(const Sweep& sweep, fs::path dir, size_t runs, size_t done_before,
                         bool write_file, bool progress_line)
    : sweep_(sweep),
      dir_(std::move(dir)),
      runs_(runs),
      done_before_(done_before),
      write_file_(write_file),
      progress_line_(progress_line),
      t0_(std::chrono::steady_clock::now()),
      last_(t0_ - std::chrono::seconds(10)) {}

bool SweepStatus::due() {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::seconds(1)) return false;
  last_ = now;
  return true;
}

void SweepStatus::report(size_t done, size_t running, size_t failed, long now_done, bool final,
                         std::ostream& out) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const double rate =
      (now_done - static_cast<long>(done_before_) * sweep_.episodes) / std::max(elapsed, 1e-9);
  const long all = static_cast<long>(runs_) * sweep_.episodes;
  const double eta = rate > 0 ? (all - now_done) / rate : -1;
  const Json st = {{"name", sweep_.name},
                   {"runs", runs_},
                   {"runs_done", done},
                   {"runs_running", running},
                   {"runs_failed", failed},
                   {"episodes_done", now_done},
                   {"episodes", all},
                   {"episodes_per_s", rate},
                   {"eta_s", eta},
                   {"finished", final}};
  if (write_file_) writeFileAtomically(dir_ / "status.json", st.dump(2) + "\n");
  if (progress_line_)
    out << "\r  runs " << done << "/" << runs_ << "  running " << running << "  " << std::fixed
        << std::setprecision(1) << rate << std::defaultfloat << " episodes/s  ETA "
        << hoursMinutesSeconds(eta) << "   " << (final ? "\n" : "") << std::flush;
}

std::string readSweepDirectory(const std::filesystem::path& dir, Sweep& sweep) {
  const std::filesystem::path file = dir / "sweep.json";
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    return dir.string() +
           " has no sweep.json: it is not a sweep directory (skygraph-run sweep makes one)";
  std::string text;
  if (const std::string e = readInputFile(file, kMaxInputFileBytes, text); !e.empty())
    return file.string() + ": " + e;
  const Json held = Json::parse(text, nullptr, false);
  if (!held.is_object() || !held.contains("source"))
    return file.string() + ": not a sweep directory's sweep.json";
  Sweep s;
  // Graph paths are relative to the sweep file's folder.
  const std::filesystem::path base =
      std::filesystem::path(held.value("file", std::string("./sweep.json"))).parent_path();
  const Problems problems = parseSweep(held["source"].dump(), file.string(), base, s);
  if (!problems.empty()) {
    std::string e = formatProblems(problems);
    if (!e.empty() && e.back() == '\n') e.pop_back();
    return e;
  }
  sweep = std::move(s);
  return {};
}

}  // namespace skygraph
