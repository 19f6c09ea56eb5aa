// Reading a run directory's episodes.csv back (written by RunRecorder for `skygraph-run`, sweeps
// and the app): for the app's plots, a sweep's summary and benchmarks alike.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace skygraph {

struct EpisodeRow {
  double episode = 0, ret = 0, steps = 0, actions = 0, sim_time = 0, wall_time = 0;
};

// The rows of RUN_DIR/episodes.csv. Returns an error that names the file and line (a missing
// file: that it is no run directory), or empty.
std::string readEpisodesCsv(const std::filesystem::path& run_dir, std::vector<EpisodeRow>& rows);

// The return column alone, as far as the file reads (empty when it does not).
std::vector<double> episodeReturns(const std::filesystem::path& run_dir);

// Follows the episodes.csv of a run that is still going: each read() parses only the bytes
// appended since the last, whole lines only (a row being written waits for the next read).
class EpisodesCsvTail {
 public:
  explicit EpisodesCsvTail(std::filesystem::path run_dir);
  // Appends the new rows to `rows`. `restarted` is set when the file shrank (a resumed run cut
  // it back to its checkpoint): then `rows` holds the file's rows from the start. A file not
  // there yet is no error; a bad row is, naming the file and line, and is read again next time.
  std::string read(std::vector<EpisodeRow>& rows, bool& restarted);
  long rowsRead() const { return rows_; }

 private:
  // Parses rows from byte `from` on; false (having taken nothing) when `check_continues` and
  // the first row there is not the next episode.
  bool readFrom(std::uintmax_t from, std::uintmax_t size, std::vector<EpisodeRow>& rows,
                bool check_continues);

  std::filesystem::path file_;
  std::uintmax_t offset_ = 0;  // bytes parsed
  long rows_ = 0;
  std::string error_;
};

}  // namespace skygraph
