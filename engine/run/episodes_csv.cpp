#include "engine/run/episodes_csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "engine/file/input_file.h"

namespace skygraph {

namespace {
const char* const kHeader = "episode,return,steps,actions,sim_time,wall_time";
constexpr std::uintmax_t kMaxBytes = std::uintmax_t{1} << 30;
}  // namespace

std::string readEpisodesCsv(const std::filesystem::path& run_dir, std::vector<EpisodeRow>& rows) {
  rows.clear();
  const std::filesystem::path file = run_dir / "episodes.csv";
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    return run_dir.string() + " has no episodes.csv: it is not a run directory";
  std::string text;
  if (std::string e = readInputFile(file, kMaxBytes, text); !e.empty()) return name + ": " + e;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != kHeader)
    return name + ":1: the header is not " + kHeader;
  static const char* const kColumns[] = {"episode", "return", "steps",
                                         "actions", "sim_time", "wall_time"};
  for (long n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    double v[6];
    const char* p = line.data();
    const char* const end = line.data() + line.size();
    const long columns = std::count(line.begin(), line.end(), ',') + 1;
    if (columns != 6)
      return name + ":" + std::to_string(n) + ": " + std::to_string(columns) + " columns, not 6";
    for (int c = 0; c < 6; ++c) {
      const char* comma = std::find(p, end, ',');
      const auto r = std::from_chars(p, comma, v[c]);
      if (r.ec != std::errc() || r.ptr != comma || !std::isfinite(v[c]))
        return name + ":" + std::to_string(n) + ": " + kColumns[c] + " '" +
               std::string(p, comma).substr(0, 40) + "' is not a number";
      if (comma != end) p = comma + 1;
    }
    rows.push_back({v[0], v[1], v[2], v[3], v[4], v[5]});
  }
  return {};
}

std::vector<double> episodeReturns(const std::filesystem::path& run_dir) {
  std::vector<EpisodeRow> rows;
  readEpisodesCsv(run_dir, rows);
  std::vector<double> r;
  r.reserve(rows.size());
  for (const EpisodeRow& row : rows) r.push_back(row.ret);
  return r;
}

}  // namespace skygraph
