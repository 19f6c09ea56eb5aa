#include "engine/run/episodes_csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include "engine/file/input_file.h"

namespace skygraph {

namespace {
const char* const kHeader = "episode,return,steps,actions,sim_time,wall_time";
constexpr std::uintmax_t kMaxBytes = std::uintmax_t{1} << 30;
// One row of the file, line `n`, or an error naming it.
std::string parseRow(const std::string& line, const std::string& name, long n, EpisodeRow& row) {
  static const char* const kColumns[] = {"episode", "return", "steps",
                                         "actions", "sim_time", "wall_time"};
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
  row = {v[0], v[1], v[2], v[3], v[4], v[5]};
  return {};
}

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
  for (long n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    EpisodeRow row;
    if (std::string e = parseRow(line, name, n, row); !e.empty()) return e;
    rows.push_back(row);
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

EpisodesCsvTail::EpisodesCsvTail(std::filesystem::path run_dir)
    : file_(std::move(run_dir) / "episodes.csv") {}

std::string EpisodesCsvTail::read(std::vector<EpisodeRow>& rows, bool& restarted) {
  restarted = false;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file_, ec);
  if (ec || size == offset_) return {};
  // Cut back: read from the start. A file cut back and grown past where the last read stopped
  // shows as a first new row that is not the next episode.
  if (size < offset_ || !readFrom(offset_, size, rows, true)) {
    restarted = true;
    rows.clear();
    offset_ = 0;
    rows_ = 0;
    readFrom(0, size, rows, false);
  }
  return error_;
}

bool EpisodesCsvTail::readFrom(std::uintmax_t from, std::uintmax_t size, std::vector<EpisodeRow>& rows,
                               bool check_continues) {
  error_.clear();
  // The byte before `from` too: where the last read stopped, a line ended.
  const std::uintmax_t back = from > 0 ? 1 : 0;
  std::ifstream in(file_, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(from - back));
  std::string text(static_cast<size_t>(std::min<std::uintmax_t>(size - from + back, kMaxBytes)), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (back && check_continues && (text.empty() || text[0] != '\n')) return false;
  text.erase(0, back);
  const std::string name = file_.string();
  const size_t before = rows.size();
  size_t at = 0;
  for (size_t nl; (nl = text.find('\n', at)) != std::string::npos; at = nl + 1) {
    const std::string line = text.substr(at, nl - at);
    if (from + at == 0) {
      if (line != kHeader) {
        error_ = name + ":1: the header is not " + kHeader;
        return true;
      }
      continue;
    }
    if (line.empty()) continue;
    EpisodeRow row;
    const std::string e = parseRow(line, name, rows_ + 2, row);
    if (check_continues && rows.size() == before && e.empty() && row.episode != static_cast<double>(rows_))
      return false;
    if (!e.empty()) {
      error_ = e;  // read again next time, from this row
      break;
    }
    rows.push_back(row);
    ++rows_;
  }
  offset_ = from + at;
  return true;
}

}  // namespace skygraph
