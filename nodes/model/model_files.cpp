#include "nodes/model/model_files.h"

#include <cmath>

#include "engine/file/input_file.h"
#include "engine/file/json_source.h"

namespace skygraph::model {

namespace {

// "file:line:column: message" for the value at `pointer` (the file alone when unknown).
std::string at(const std::filesystem::path& path, const JsonSource& src, const std::string& pointer,
               const std::string& message) {
  const SourcePos p = src.at(pointer);
  std::string where = path.string();
  if (p.line > 0) where += ":" + std::to_string(p.line) + ":" + std::to_string(p.column);
  return where + ": " + message;
}

bool parse(const std::filesystem::path& path, const char* what, JsonSource& src,
           std::string& error) {
  std::string text;
  if (const std::string e = readInputFile(path, kMaxInputFileBytes, text); !e.empty()) {
    error = path.string() + ": " + what + ": " + e;
    return false;
  }
  JsonError je;
  if (!parseJsonSource(text, JsonLimits{}, src, je)) {
    error = path.string() + ":" + std::to_string(je.pos.line) + ":" +
            std::to_string(je.pos.column) + ": " + je.message;
    return false;
  }
  if (!src.value.is_object()) {
    error = at(path, src, "", std::string(what) + " must be a JSON object");
    return false;
  }
  return true;
}

std::string vectorText(const Eigen::VectorXd& v) {
  std::string s = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + formatNumber(v[i]);
  return s + ")";
}

}  // namespace

bool readRewardSources(const std::filesystem::path& path, const Eigen::VectorXd& state_min,
                       const Eigen::VectorXd& state_max, std::vector<RewardSource>& sources,
                       std::string& error) {
  JsonSource src;
  if (!parse(path, "a reward-source file", src, error)) return false;
  const Json& j = src.value;
  if (!j.contains("skygraph_reward_sources") || j.at("skygraph_reward_sources") != 1) {
    error = at(path, src, "", "not a reward-source file (needs \"skygraph_reward_sources\": 1)");
    return false;
  }
  if (!j.contains("sources") || !j.at("sources").is_array() || j.at("sources").empty()) {
    error = at(path, src, "", "\"sources\" must be a non-empty list of {\"x\": [...], \"reward\": R}");
    return false;
  }
  std::vector<RewardSource> out;
  for (size_t i = 0; i < j.at("sources").size(); ++i) {
    const std::string p = "/sources/" + std::to_string(i);
    const Json& s = j.at("sources").at(i);
    const std::string name = "source " + std::to_string(i);
    if (!s.is_object() || !s.contains("x") || !s.contains("reward")) {
      error = at(path, src, p, name + " needs \"x\" and \"reward\"");
      return false;
    }
    RewardSource r;
    if (auto e = fromJson(s.at("x"), r.x)) {
      error = at(path, src, p + "/x", name + ": x: " + *e);
      return false;
    }
    if (auto e = fromJson(s.at("reward"), r.reward); e || !std::isfinite(r.reward)) {
      error = at(path, src, p + "/reward", name + ": the reward must be a finite number");
      return false;
    }
    if (r.x.size() != state_min.size()) {
      error = at(path, src, p + "/x",
                 name + ": x has " + std::to_string(r.x.size()) + " elements; the state has " +
                     std::to_string(state_min.size()));
      return false;
    }
    for (Eigen::Index d = 0; d < r.x.size(); ++d)
      if (!std::isfinite(r.x[d]) || r.x[d] < state_min[d] || r.x[d] > state_max[d]) {
        error = at(path, src, p + "/x",
                   name + ": x = " + vectorText(r.x) + " lies outside the state space " +
                       vectorText(state_min) + " to " + vectorText(state_max) +
                       " (parameters state_min, state_max)");
        return false;
      }
    out.push_back(std::move(r));
  }
  sources = std::move(out);
  return true;
}

bool readReusedDynamics(const std::filesystem::path& path, ReusedDynamics& out,
                        std::string& error) {
  JsonSource src;
  if (!parse(path, "a model file", src, error)) return false;
  const Json& j = src.value;
  if (!j.contains("skygraph_model") || j.at("skygraph_model") != 1) {
    error = at(path, src, "", "not a model file (needs \"skygraph_model\": 1)");
    return false;
  }
  if (j.value("kind", std::string()) != "MixFS") {
    error = at(path, src, j.contains("kind") ? "/kind" : "",
               "\"kind\" must be \"MixFS\": only a MixFS model has the A_a and d_a that section "
               "5.4.1 reuses");
    return false;
  }
  ReusedDynamics r;
  for (auto [key, target] : {std::pair{"state_dimension", &r.state_dimension},
                             std::pair{"actions", &r.actions}}) {
    if (!j.contains(key) || fromJson(j.at(key), *target) || *target < 1) {
      error = at(path, src, j.contains(key) ? std::string("/") + key : "",
                 std::string("\"") + key + "\" must be a whole number >= 1");
      return false;
    }
  }
  if (j.contains("state") && j.at("state").is_string()) r.state = j.at("state").get<std::string>();
  const auto n = static_cast<size_t>(r.actions);
  for (const char* key : {"A", "d"}) {
    if (!j.contains(key) || !j.at(key).is_array() || j.at(key).size() != n) {
      error = at(path, src, j.contains(key) ? std::string("/") + key : "",
                 std::string("\"") + key + "\" must list one entry per action (" +
                     std::to_string(n) + ")");
      return false;
    }
  }
  const Eigen::Index dim = r.state_dimension;
  for (size_t a = 0; a < n; ++a) {
    Eigen::MatrixXd A;
    Eigen::VectorXd d;
    const std::string pa = "/A/" + std::to_string(a), pd = "/d/" + std::to_string(a);
    if (auto e = fromJson(j.at("A").at(a), A); e || A.rows() != dim || A.cols() != dim) {
      error = at(path, src, pa, "A of action " + std::to_string(a) + " must be a " +
                                    std::to_string(dim) + "x" + std::to_string(dim) + " matrix");
      return false;
    }
    if (auto e = fromJson(j.at("d").at(a), d); e || d.size() != dim) {
      error = at(path, src, pd, "d of action " + std::to_string(a) + " must have " +
                                    std::to_string(dim) + " elements");
      return false;
    }
    if (!A.allFinite() || !d.allFinite()) {
      error = at(path, src, pa, "action " + std::to_string(a) + ": A and d must be finite");
      return false;
    }
    r.A.push_back(std::move(A));
    r.d.push_back(std::move(d));
  }
  out = std::move(r);
  return true;
}

std::string mixfsFileText(const MixFSDynamics& model, const std::string& state) {
  Json j = model.save();
  j["skygraph_model"] = 1;
  j["kind"] = "MixFS";
  j["state_dimension"] = model.stateSize();
  j["actions"] = model.actionCount();
  j["features"] = model.featureSize();
  if (!state.empty()) j["state"] = state;
  return j.dump(1) + "\n";
}

}  // namespace skygraph::model
