#include "nodes/bf/bf_file.h"

#include "engine/core/json_value.h"
#include "engine/file/input_file.h"
#include "engine/run/atomic_file.h"

namespace skygraph::bf {

bool readBfFile(const std::filesystem::path& path, std::vector<Gaussian>& bfs, std::string& error,
                std::string* state) {
  const std::string name = "BF file '" + path.string() + "'";
  std::string text;
  // The limit of graph files: a BF file is an input of the graph like a library.
  if (const std::string e = readInputFile(path, kMaxInputFileBytes, text); !e.empty()) {
    error = name + ": " + e;
    return false;
  }
  Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    error = name + " is not a JSON object";
    return false;
  }
  if (!j.contains("skygraph_bfs") || !j.contains("dimension") || !j.contains("bfs") ||
      !j.at("bfs").is_array()) {
    error = name + " lacks \"skygraph_bfs\", \"dimension\" or the \"bfs\" array";
    return false;
  }
  int dim = 0;
  if (fromJson(j.at("dimension"), dim) || dim < 1) {
    error = name + ": \"dimension\" must be a whole number >= 1";
    return false;
  }
  if (j.contains("state") && !j.at("state").is_string()) {
    error = name + ": \"state\" must be a text";
    return false;
  }
  std::vector<Gaussian> out;
  for (size_t k = 0; k < j.at("bfs").size(); ++k) {
    const Json& b = j.at("bfs").at(k);
    const std::string where = name + ", BF " + std::to_string(k);
    Gaussian g;
    if (!b.is_object() || !b.contains("mu") || !b.contains("sigma")) {
      error = where + ": needs \"mu\" and \"sigma\"";
      return false;
    }
    if (auto e = fromJson(b.at("mu"), g.mu)) {
      error = where + ": mu: " + *e;
      return false;
    }
    if (auto e = fromJson(b.at("sigma"), g.sigma)) {
      error = where + ": sigma: " + *e;
      return false;
    }
    if (g.mu.size() != dim || g.sigma.rows() != dim || g.sigma.cols() != dim) {
      error = where + ": mu and sigma must have dimension " + std::to_string(dim) + " (mu has " +
              std::to_string(g.mu.size()) + ", sigma is " + std::to_string(g.sigma.rows()) + "x" +
              std::to_string(g.sigma.cols()) + ")";
      return false;
    }
    out.push_back(std::move(g));
  }
  if (out.empty()) {
    error = name + " holds no BFs";
    return false;
  }
  if (auto problems = validate(out); !problems.empty()) {
    error = name + ": " + problems.front();
    return false;
  }
  bfs = std::move(out);
  if (state) *state = j.value("state", std::string());
  return true;
}

std::string bfFileText(const std::vector<Gaussian>& bfs, const std::string& allocation,
                       const std::string& state) {
  Json list = Json::array();
  for (const Gaussian& g : bfs) list.push_back({{"mu", toJson(g.mu)}, {"sigma", toJson(g.sigma)}});
  Json j = {{"skygraph_bfs", 1},
            {"dimension", bfs.empty() ? 0 : bfs.front().mu.size()},
            {"allocation", allocation},
            {"bfs", std::move(list)}};
  if (!state.empty()) j["state"] = state;
  return j.dump(1) + "\n";
}

std::string writeBfFile(const std::filesystem::path& path, const std::vector<Gaussian>& bfs,
                        const std::string& allocation, const std::string& state) {
  return writeFileAtomically(path, bfFileText(bfs, allocation, state));
}

}  // namespace skygraph::bf
