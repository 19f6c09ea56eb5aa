#include "engine/sweep/sweep_file.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "engine/file/graph_file.h"
#include "engine/file/input_file.h"
#include "engine/file/json_source.h"
#include "engine/sweep/slurm_time.h"

namespace skygraph {

namespace fs = std::filesystem;

namespace {

// A condition id becomes a folder name.
bool validId(const std::string& id) {
  if (id.empty() || id.size() > 100 || id[0] == '.' || id[0] == '-') return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

// The text of a grid value inside an id: 0.5 -> "0.5", "lying" -> "lying".
std::string idText(const Json& v) {
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') c = '_';
  return s;
}

class Reader {
 public:
  Reader(const JsonSource& src, std::string file, Problems& problems)
      : src_(src), file_(std::move(file)), problems_(problems) {}

  SourcePos pos(const std::string& pointer) const { return src_.at(pointer); }
  void problem(const std::string& pointer, const std::string& message) {
    problems_.push_back({file_, src_.at(pointer), message});
  }
  const Json* member(const Json& obj, const std::string& pointer, const char* key, bool required) {
    if (obj.contains(key)) return &obj.at(key);
    if (required) problem(pointer, std::string("\"") + key + "\" is missing");
    return nullptr;
  }
  bool text(const Json& obj, const std::string& pointer, const char* key, std::string& out,
            bool required) {
    const Json* v = member(obj, pointer, key, required);
    if (!v) return !required;
    if (!v->is_string()) {
      problem(pointer + "/" + key, std::string("\"") + key + "\" must be a string");
      return false;
    }
    out = v->get<std::string>();
    return true;
  }
  bool count(const Json& obj, const std::string& pointer, const char* key, long min, long& out,
             bool required) {
    const Json* v = member(obj, pointer, key, required);
    if (!v) return !required;
    if (!v->is_number_integer() || v->get<long long>() < min || v->get<long long>() > (1LL << 40)) {
      problem(pointer + "/" + key, std::string("\"") + key + "\" must be a whole number >= " +
                                       std::to_string(min) + ", not " + v->dump());
      return false;
    }
    out = static_cast<long>(v->get<long long>());
    return true;
  }
  bool range(const Json& v, const std::string& pointer, long episodes, long& first, long& last) {
    if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer() ||
        v[0].get<long long>() < 0 || v[1].get<long long>() < v[0].get<long long>()) {
      problem(pointer, "an episode range is [first, last] with 0 <= first <= last, not " + v.dump());
      return false;
    }
    first = static_cast<long>(v[0].get<long long>());
    last = static_cast<long>(v[1].get<long long>());
    if (last >= episodes) {
      problem(pointer, "episode " + std::to_string(last) + " is past the sweep's " +
                           std::to_string(episodes) + " episodes (0-" +
                           std::to_string(episodes - 1) + ")");
      return false;
    }
    return true;
  }

 private:
  const JsonSource& src_;
  std::string file_;
  Problems& problems_;
};

void readConditions(Reader& r, const Json& list, const fs::path& base, Sweep& s) {
  if (!list.is_array() || list.empty()) {
    r.problem("/conditions", "\"conditions\" must be a non-empty list");
    return;
  }
  std::set<std::string> ids;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string at = "/conditions/" + std::to_string(i);
    const Json& c = list[i];
    if (!c.is_object()) {
      r.problem(at, "a condition is an object with \"id\" and \"graph\"");
      continue;
    }
    for (const auto& [key, v] : c.items())
      if (key != "id" && key != "graph" && key != "set" && key != "grid")
        r.problem(at + "/" + key, "unknown key \"" + key + "\" (a condition has id, graph, set, grid)");
    std::string id, graph;
    if (!r.text(c, at, "id", id, true) || !r.text(c, at, "graph", graph, true)) continue;
    if (!validId(id)) {
      r.problem(at + "/id", "condition id '" + id + "' must be a folder name: letters, digits, "
                            "'_', '-', '.', not starting with '.' or '-'");
      continue;
    }
    SweepCondition base_cond{id, fs::absolute(base / graph).lexically_normal(), {}, r.pos(at).line};
    if (const Json* set = r.member(c, at, "set", false)) {
      if (!set->is_object()) {
        r.problem(at + "/set", "\"set\" maps graph parameter names to values");
        continue;
      }
      for (const auto& [name, v] : set->items()) base_cond.sets.emplace_back(name, v.dump());
    }
    // A grid: one condition for each combination of the listed values.
    std::vector<SweepCondition> expanded{base_cond};
    if (const Json* grid = r.member(c, at, "grid", false)) {
      if (!grid->is_object() || grid->empty()) {
        r.problem(at + "/grid", "\"grid\" maps graph parameter names to lists of values");
        continue;
      }
      for (const auto& [name, values] : grid->items()) {
        if (!values.is_array() || values.empty()) {
          r.problem(at + "/grid/" + pointerToken(name), "grid values of '" + name + "' must be a non-empty list");
          expanded.clear();
          break;
        }
        std::vector<SweepCondition> next;
        // One parameter: <id>-<value>; several: <id>-<name>-<value>-<name>-<value>.
        const std::string prefix = grid->size() == 1 ? "-" : "-" + name + "-";
        for (const SweepCondition& e : expanded)
          for (const Json& v : values) {
            SweepCondition n = e;
            n.id += prefix + idText(v);
            n.sets.emplace_back(name, v.dump());
            next.push_back(std::move(n));
          }
        expanded = std::move(next);
      }
    }
    for (SweepCondition& e : expanded) {
      if (!ids.insert(e.id).second) {
        r.problem(at + "/id", "condition id '" + e.id + "' is used twice");
        continue;
      }
      s.conditions.push_back(std::move(e));
    }
  }
}

void readSeeds(Reader& r, const Json& v, Sweep& s) {
  if (v.is_object()) {
    long first = 0, count = 0;
    if (!r.count(v, "/seeds", "first", 0, first, true) || !r.count(v, "/seeds", "count", 1, count, true))
      return;
    for (long k = 0; k < count; ++k) s.seeds.push_back(static_cast<std::uint64_t>(first + k));
    return;
  }
  if (!v.is_array() || v.empty()) {
    r.problem("/seeds", "\"seeds\" is a list of whole numbers or {\"first\": F, \"count\": N}");
    return;
  }
  std::set<std::uint64_t> seen;
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string at = "/seeds/" + std::to_string(i);
    if (!v[i].is_number_integer() || v[i].get<long long>() < 0) {
      r.problem(at, "a seed is a whole number >= 0, not " + v[i].dump());
      continue;
    }
    const auto seed = static_cast<std::uint64_t>(v[i].get<long long>());
    if (!seen.insert(seed).second) {
      r.problem(at, "seed " + std::to_string(seed) + " is listed twice: the two runs would be the same");
      continue;
    }
    s.seeds.push_back(seed);
  }
}

void readClaims(Reader& r, const Json& list, Sweep& s) {
  if (!list.is_array()) {
    r.problem("/claims", "\"claims\" must be a list");
    return;
  }
  std::set<std::string> ids;
  for (const SweepCondition& c : s.conditions) ids.insert(c.id);
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string at = "/claims/" + std::to_string(i);
    const Json& c = list[i];
    if (!c.is_object()) {
      r.problem(at, "a claim is an object");
      continue;
    }
    SweepClaim claim;
    if (!r.text(c, at, "text", claim.text, true) || !r.text(c, at, "thesis", claim.thesis, true) ||
        !r.text(c, at, "condition", claim.condition, true))
      continue;
    // Exactly one of the four comparisons, with a value of its kind.
    int kinds = 0;
    bool ok = true;
    for (const auto& [key, kind] : {std::pair{"above", SweepClaim::Kind::Above},
                                    {"below", SweepClaim::Kind::Below},
                                    {"at_least", SweepClaim::Kind::AtLeast},
                                    {"at_most", SweepClaim::Kind::AtMost},
                                    {"faster_than", SweepClaim::Kind::Faster}}) {
      if (!c.contains(key)) continue;
      ++kinds;
      claim.kind = kind;
      const Json& v = c.at(key);
      const bool compare = kind == SweepClaim::Kind::Above || kind == SweepClaim::Kind::Below ||
                           kind == SweepClaim::Kind::Faster;
      if (compare && v.is_string()) {
        claim.other = v.get<std::string>();
      } else if (!compare && v.is_number()) {
        claim.value = v.get<double>();
      } else {
        r.problem(at + "/" + key, std::string("\"") + key + "\" takes " +
                                      (compare ? "a condition id" : "a number"));
        ok = false;
      }
    }
    if (kinds != 1) {
      r.problem(at, std::string("a claim says ") + (kinds ? "only " : "") +
                        "one of \"above\", \"below\", \"at_least\", \"at_most\", "
                        "\"faster_than\"");
      continue;
    }
    if (claim.kind == SweepClaim::Kind::Faster) {
      if (s.speed_fraction <= 0) {
        r.problem(at + "/faster_than", "\"faster_than\" needs \"summary\": {\"speed\": F}, the "
                                       "fraction of the final return that measures speed");
        ok = false;
      }
      if (c.contains("episodes")) {
        r.problem(at + "/episodes", "a \"faster_than\" claim compares whole runs: no \"episodes\"");
        ok = false;
      }
      for (const std::string& id : {claim.condition, claim.other})
        if (!ids.count(id)) {
          r.problem(at, "no condition '" + id + "' in this sweep");
          ok = false;
        }
      if (ok) s.claims.push_back(std::move(claim));
      continue;
    }
    for (const std::string& id : {claim.condition, claim.other})
      if (!id.empty() && !ids.count(id)) {
        r.problem(at, "no condition '" + id + "' in this sweep");
        ok = false;
      }
    const Json* eps = r.member(c, at, "episodes", true);
    if (!ok || !eps || !r.range(*eps, at + "/episodes", s.episodes, claim.first, claim.last))
      continue;
    s.claims.push_back(std::move(claim));
  }
}

// What each Slurm array task asks for: one run's time and memory, and how many runs it runs.
void readSlurm(Reader& r, const Json& sl, Sweep& s) {
  if (!sl.is_object()) {
    r.problem("/slurm", "\"slurm\" is an object with \"time\", \"memory\" and \"runs_per_task\"");
    return;
  }
  for (const auto& [key, v] : sl.items())
    if (key != "time" && key != "memory" && key != "runs_per_task")
      r.problem("/slurm/" + pointerToken(key),
                "unknown key \"" + key + "\" (\"slurm\" has time, memory, runs_per_task)");
  std::string time;
  if (r.text(sl, "/slurm", "time", time, false) && sl.contains("time") &&
      !parseSlurmTime(time, s.slurm_time_s))
    r.problem("/slurm/time", "\"time\" is one run's time limit as sbatch --time reads it "
                             "(M, M:S, H:M:S, D-H, D-H:M, D-H:M:S; more than 0, at most a year), "
                             "not '" + time + "'");
  if (r.text(sl, "/slurm", "memory", s.slurm_memory, false) && sl.contains("memory")) {
    const std::string& m = s.slurm_memory;
    const size_t digits = m.find_first_not_of("0123456789");
    const bool unit = digits + 1 == m.size() && std::string("KMGT").find(m.back()) != std::string::npos;
    if (m.empty() || m.size() > 12 || digits == 0 || (digits != std::string::npos && !unit))
      r.problem("/slurm/memory", "\"memory\" is one run's memory as sbatch --mem reads it: a whole "
                                 "number of megabytes, or one with K, M, G or T after it, not '" + m + "'");
  }
  if (const Json* g = r.member(sl, "/slurm", "runs_per_task", false)) {
    if (!g->is_number_integer() || g->get<long long>() < 1 || g->get<long long>() > kMaxRunsPerTask)
      r.problem("/slurm/runs_per_task", "\"runs_per_task\" must be a whole number from 1 to " +
                                            std::to_string(kMaxRunsPerTask) + ", not " + g->dump());
    else
      s.slurm_runs_per_task = static_cast<long>(g->get<long long>());
  }
}

}  // namespace

Problems parseSweep(std::string_view text, const std::string& label, const fs::path& base,
                    Sweep& s) {
  Problems problems;
  JsonSource src;
  JsonError error;
  if (!parseJsonSource(text, {}, src, error)) {
    problems.push_back({label, error.pos, error.message});
    return problems;
  }
  Reader r(src, label, problems);
  const Json& j = src.value;
  if (!j.is_object()) {
    r.problem("", "a sweep file is a JSON object");
    return problems;
  }
  if (!j.contains("skygraph_sweep") || j["skygraph_sweep"] != kSweepFormatVersion) {
    r.problem(j.contains("skygraph_sweep") ? "/skygraph_sweep" : "",
              "\"skygraph_sweep\": " + std::to_string(kSweepFormatVersion) +
                  " is missing or another version: this is no sweep file this build reads");
    return problems;
  }
  static const std::set<std::string> kKeys = {"skygraph_sweep", "name", "description", "figure",
                                              "conditions", "seeds", "episodes",
                                              "checkpoint_every", "summary", "claims", "slurm"};
  for (const auto& [key, v] : j.items())
    if (!kKeys.count(key)) r.problem("/" + pointerToken(key), "unknown key \"" + key + "\"");
  s = Sweep{};
  s.source = j;
  r.text(j, "", "name", s.name, true);
  r.text(j, "", "description", s.description, false);
  r.text(j, "", "figure", s.figure, false);
  r.count(j, "", "episodes", 1, s.episodes, true);
  r.count(j, "", "checkpoint_every", 0, s.checkpoint_every, false);
  if (const Json* seeds = r.member(j, "", "seeds", true)) readSeeds(r, *seeds, s);
  if (const Json* c = r.member(j, "", "conditions", true)) readConditions(r, *c, base, s);
  if (const Json* sum = r.member(j, "", "summary", false)) {
    if (!sum->is_object()) {
      r.problem("/summary", "\"summary\" is an object with \"windows\", \"filter_episodes\" and "
                            "\"speed\"");
    } else {
      for (const auto& [key, v] : sum->items())
        if (key != "windows" && key != "filter_episodes" && key != "speed")
          r.problem("/summary/" + pointerToken(key),
                    "unknown key \"" + key + "\" (\"summary\" has windows, filter_episodes, speed)");
      if (const Json* f = r.member(*sum, "/summary", "speed", false)) {
        if (!f->is_number() || !(f->get<double>() > 0) || f->get<double>() > 1)
          r.problem("/summary/speed", "\"speed\" is a fraction in (0, 1] of the final return");
        else
          s.speed_fraction = f->get<double>();
      }
      if (const Json* w = r.member(*sum, "/summary", "windows", false)) {
        if (!w->is_array()) r.problem("/summary/windows", "\"windows\" is a list of [first, last]");
        else
          for (size_t i = 0; i < w->size(); ++i) {
            long a = 0, b = 0;
            if (s.episodes > 0 &&
                r.range((*w)[i], "/summary/windows/" + std::to_string(i), s.episodes, a, b))
              s.windows.emplace_back(a, b);
          }
      }
      if (const Json* f = r.member(*sum, "/summary", "filter_episodes", false)) {
        if (!f->is_number() || f->get<double>() < 0)
          r.problem("/summary/filter_episodes", "\"filter_episodes\" is a time constant >= 0 in episodes");
        else
          s.filter_episodes = f->get<double>();
      }
    }
  }
  if (const Json* c = r.member(j, "", "claims", false); c && s.episodes > 0) readClaims(r, *c, s);
  if (const Json* sl = r.member(j, "", "slurm", false)) readSlurm(r, *sl, s);
  return problems;
}

Problems readSweepFile(const fs::path& file, const NodeRegistry& registry, Sweep& s) {
  const std::string label = file.string();
  std::string text;
  if (const std::string e = readInputFile(file, kMaxInputFileBytes, text); !e.empty())
    return {{label, {}, e}};
  Problems problems = parseSweep(text, label, fs::absolute(file).parent_path(), s);
  if (!problems.empty()) return problems;
  // Each condition's graph must load with its values: a typo fails here, not in run 37 of 50.
  for (const SweepCondition& c : s.conditions) {
    LoadOptions o;
    o.sets = c.sets;
    LoadResult loaded = loadGraphFile(c.graph, registry, o);
    for (Problem p : loaded.problems) {
      if (p.file.empty() || p.file == "<graph>") p.file = c.graph.string();  // a --set problem
      problems.push_back({label, {c.line, 1}, "condition '" + c.id + "': " + p.format()});
    }
  }
  return problems;
}

fs::path runPath(const fs::path& dir, const SweepCondition& c, std::uint64_t seed) {
  return dir / c.id / ("seed-" + std::to_string(seed));
}

std::string sweepTitle(const Sweep& s) {
  const std::string prefix = "Figure " + s.figure;
  if (s.figure.empty() || s.name.rfind(prefix, 0) == 0) return s.name;
  return prefix + ": " + s.name;
}

Json sweepPlan(const Sweep& s) {
  Json conditions = Json::array();
  for (const SweepCondition& c : s.conditions) {
    Json sets = Json::object();
    for (const auto& [k, v] : c.sets) sets[k] = v;
    conditions.push_back({{"id", c.id}, {"graph", c.graph.string()}, {"set", sets}});
  }
  return {{"conditions", conditions},
          {"seeds", s.seeds},
          {"episodes", s.episodes},
          {"checkpoint_every", s.checkpoint_every}};
}

}  // namespace skygraph
