#include "nodes/ls/ls_fusion_node.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "engine/core/graph.h"
#include "nodes/bf/bf_file.h"
#include "nodes/bf/ngnet_node.h"
#include "nodes/fa/fa_nodes.h"

namespace skygraph {

namespace {

constexpr const char* kRoles[] = {"bf", "act", "q", "learner"};
constexpr const char* kCoupling = "coupling_matrix";  // HumanoidDoF's C_U

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

ls::Strategy strategyOf(const std::string& name) {
  for (auto s : {ls::Strategy::scratch, ls::Strategy::accelerating, ls::Strategy::freeing,
                 ls::Strategy::planning})
    if (ls::strategyName(s) == name) return s;
  throw std::invalid_argument("no learning strategy '" + name + "'");
}

Json statsJson(const ls::RewardStatistics& s) {
  return {{"mean", s.mean}, {"mean_square", s.mean_square}, {"sigma_max", s.sigma_max}};
}

fa::WireFitting* wireFittingOf(Module& q) {
  auto* port = dynamic_cast<OutPort<fa::ActionValueFunction*>*>(q.port("avf"));
  return port ? dynamic_cast<fa::WireFitting*>(port->get()) : nullptr;
}

}  // namespace

std::vector<ConfigProblem> LSFusionNode::configure() {
  std::vector<ConfigProblem> problems;
  const auto ids = spaceIds();
  if (ids.empty())
    problems.push_back(
        {"spaces", "names no space pair (a DoF configuration): LS fusion needs one"});
  for (const auto& s : ids) {
    if (!isValidNodeId(s)) problems.push_back({"spaces", "'" + s + "' is not a node id prefix"});
    if (std::count(ids.begin(), ids.end(), s) > 1)
      problems.push_back({"spaces", "'" + s + "' is given twice"});
  }
  for (const auto& s : splitList(no_default_bfs()))
    if (!contains(ids, s))
      problems.push_back({"no_default_bfs", "'" + s + "' is not one of `spaces`"});
  const auto names = splitList(strategies());
  if (names.empty()) problems.push_back({"strategies", "names no learning strategy"});
  for (const auto& n : names) {
    if (n == "planning")
      problems.push_back({"strategies", "LS-planning needs a discrete action space and models; "
                                        "this node builds WF-DCOB behaviors only"});
    else if (n != "scratch" && n != "accelerating" && n != "freeing")
      problems.push_back({"strategies", "'" + n + "' is not scratch, accelerating or freeing"});
  }
  if (!(f_accel() < 1.0)) problems.push_back({"f_accel", "must be below 1 (eq. 6.10)"});
  return problems;
}

std::vector<std::string> LSFusionNode::spaceIds() const { return splitList(spaces()); }

std::string LSFusionNode::behaviorPrefix(const ls::Behavior& b) const {
  // Flat ids (a graph file reserves '/' for composites), so the canvas and a saved graph can
  // hold the generated modules.
  return id() + "_" + b.id + "_";
}

Module& LSFusionNode::moduleOf(const std::string& node) const {
  Module* m = graph()->find(node);
  if (!m) throw std::runtime_error("no node '" + node + "'");
  return *m;
}

const Eigen::MatrixXd* LSFusionNode::matrixPort(const std::string& node,
                                                const std::string& port) const {
  Module* m = graph()->find(node);
  auto* p = m ? dynamic_cast<OutPort<Eigen::MatrixXd>*>(m->port(port)) : nullptr;
  return p ? &p->get() : nullptr;
}

void LSFusionNode::reset() {
  if (!graph()) return;
  const auto ids = spaceIds();
  const auto no_bfs = splitList(no_default_bfs());
  const auto names = splitList(strategies());
  // The templates: every role there, linked only among themselves and from the space's DoF node.
  for (const auto& s : ids) {
    const std::string T = templatePrefix(s);
    std::vector<const Module*> members;
    for (const char* role : kRoles) {
      Module* m = graph()->find(T + role);
      if (!m) fail("parameter 'spaces': space '" + s + "' has no template node '" + T + role + "'");
      members.push_back(m);
    }
    const Module* dof = graph()->find(T + "dof");
    if (!dof) fail("parameter 'spaces': space '" + s + "' has no DoF node '" + T + "dof'");
    for (const Link& l : graph()->links()) {
      const Module* from = &l.from->owner();
      const Module* to = &l.to->owner();
      const bool from_in = std::find(members.begin(), members.end(), from) != members.end();
      const bool to_in = std::find(members.begin(), members.end(), to) != members.end();
      if (to_in && !(from_in || from == dof))
        fail("template '" + to->id() + "' is linked from '" + l.from->label() +
             "': a template links only to its own space (`" + T + "*`)");
      if (from_in && !to_in)
        fail("template '" + from->id() + "' is linked to '" + l.to->label() +
             "': a template must not run; LS fusion links the behaviors it builds");
    }
  }
  std::vector<ls::SpacePair> pairs;
  std::vector<std::pair<std::string, Eigen::MatrixXd>> couplings;
  for (const auto& s : ids) {
    // Lineages name a space by its DoF (S(3)->F(3->5), as table 6.1 does).
    auto* n_d = dynamic_cast<OutPort<int>*>(moduleOf(templatePrefix(s) + "dof").port("size"));
    pairs.push_back({s, true, !contains(no_bfs, s), false,
                     n_d && n_d->get() > 0 ? std::to_string(n_d->get()) : s});
    if (const Eigen::MatrixXd* C = matrixPort(templatePrefix(s) + "dof", kCoupling))
      couplings.emplace_back(s, *C);
  }
  ls::FusionParams p;
  p.f_ucb = f_ucb();
  p.alpha_R = alpha_R();
  p.n_lsbh = n_lsbh();
  p.n_lssp = n_lssp();
  p.tau_lsd0 = tau_lsd0();
  p.tau_lsd_decay = tau_lsd_decay();
  p.sigma_th = sigma_th();
  p.max_behaviors = max_behaviors();
  p.scratch = contains(names, "scratch");
  p.accelerating = contains(names, "accelerating");
  p.freeing = contains(names, "freeing");
  p.planning = false;
  // Freeing maps BFs over joint angles (eqs. 6.15-6.16 with D_X of the angles).
  if (p.freeing)
    for (const auto& s : ids) {
      PortBase* in = moduleOf(templatePrefix(s) + "bf").port("state");
      if (!in || in->peers().empty() || in->peers()[0]->name() != "joint_angles")
        fail("parameter 'strategies': LS-freeing maps BFs over a DoF node's joint_angles, and '" +
             templatePrefix(s) + "bf.state' is not linked from one");
    }
  try {
    fusion_ = std::make_unique<ls::LsFusion>(
        p, std::move(pairs),
        couplings.size() == ids.size() ? ls::freeingDirections(couplings)
                                       : std::vector<ls::FreeingDirection>{});
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  active_.clear();
  to_init_.clear();
  selected_ = -1;
  count_ = 0;
  last_R_ = 0.0;
}

void LSFusionNode::onEpisodePrepare(const EpisodeInfo& e) {
  if (!fusion_->selectsAt(e.episode)) return;
  // A fresh run (no behavior yet) of a graph saved with an earlier run's generated modules: those
  // are not this run's, and their ids are about to be built again. (A resumed run has its
  // behaviors back from the checkpoint and keeps its modules.)
  if (fusion_->behaviors().empty())
    for (const auto& m : graph()->modules())
      if (m->id().rfind(id() + "_B", 0) == 0) graph()->post(RemoveModule{m->id()});
  // Who is linked now, and the spaces of those the limit may drop (their records go with them).
  std::string active_space;
  std::vector<std::pair<std::string, std::string>> before;
  for (const auto& b : fusion_->behaviors()) {
    before.emplace_back(b.id, b.space);
    if (b.id == active_) active_space = b.space;
  }
  auto uniform = [this] { return rng().uniform(); };
  ls::LsFusion::Selection sel;
  try {
    sel = fusion_->select(e.episode, task_name(), nullptr, uniform);
  } catch (const std::exception& ex) {
    fail(ex.what());
  }
  const ls::Behavior& next = fusion_->behaviors()[sel.index];
  if (next.id != active_ && !active_.empty()) {
    ls::Behavior old;
    old.id = active_;
    old.space = active_space;
    postActivation(old, false);
  }
  for (const auto& gone : sel.removed)
    for (const char* role : kRoles) graph()->post(RemoveModule{id() + "_" + gone + "_" + role});
  if (sel.generated) {
    postBuild(next);
    if (next.ls != ls::Strategy::scratch) to_init_ = next.id;
  }
  if (next.id != active_) postActivation(next, true);
  active_ = next.id;
  selected_ = std::stoi(next.id.substr(1));
  count_ = static_cast<int>(fusion_->behaviors().size());
  Json considered = Json::array();
  for (std::size_t i = 0; i < sel.considered.size(); ++i)
    considered.push_back({{"behavior", sel.considered[i]},
                          {"p", sel.probabilities[static_cast<Eigen::Index>(i)]}});
  graph()->publish({{"type", "ls_selection"},
                    {"module", id()},
                    {"behavior", next.id},
                    {"lineage", next.lineage},
                    {"strategy", std::string(ls::strategyName(next.ls))},
                    {"space", next.space},
                    {"generated", sel.generated},
                    {"removed", sel.removed},
                    {"considered", considered}});
}

void LSFusionNode::postBuild(const ls::Behavior& b) {
  const std::string T = templatePrefix(b.space);
  const std::string B = behaviorPrefix(b);
  const ls::Behavior* src = b.src.empty() ? nullptr : fusion_->find(b.src);
  const std::string S = src ? behaviorPrefix(*src) : "";
  for (const char* role : kRoles) {
    const Module& tm = moduleOf(T + role);
    Json params = Json::object();
    for (const ParamBase* p : tm.params())
      if (!p->spec().limits.run_output) params[p->name()] = p->value();
    const std::string r = role;
    if (src && r == "bf") {
      // K of the source: as it is (LS-accelerating), or mapped to the larger space (LS-freeing).
      auto* port = dynamic_cast<OutPort<bf::NGnet>*>(moduleOf(S + "bf").port("bfs"));
      std::vector<bf::Gaussian> bfs = port->get().bfs();
      if (b.ls == ls::Strategy::freeing) {
        const Eigen::MatrixXd& C_src = *matrixPort(templatePrefix(src->space) + "dof", kCoupling);
        const Eigen::MatrixXd& Cq_dest = *matrixPort(T + "dof", "angle_reduction");
        const Eigen::MatrixXd D_X = ls::stateFreeing(Cq_dest, C_src);
        std::vector<bf::Gaussian> freed;
        for (const auto& g : bfs) {
          // The freed directions get the source BF's mean variance (transfer.h says why).
          const double v = g.sigma.trace() / static_cast<double>(g.sigma.rows());
          auto one = ls::freeBFs({g}, D_X, v * Eigen::MatrixXd::Identity(D_X.rows(), D_X.rows()));
          freed.push_back(std::move(one.front()));
        }
        bfs = std::move(freed);
      }
      PortBase* state_in = tm.port("state");
      const std::string meaning =
          state_in && !state_in->peers().empty() ? state_in->peers()[0]->meaning() : "";
      const std::string name = id() + "/" + b.id + "_bfs.json";
      std::string why;
      const std::string text =
          bf::bfFileText(bfs, "LS-" + std::string(ls::strategyName(b.ls)), meaning);
      std::optional<std::filesystem::path> written = graph()->writeOutput(name, text, why);
      if (!written) {
        // No run directory (a run in the app without one): a private temporary folder.
        const auto dir = std::filesystem::temp_directory_path() /
                         ("skygraph-ls-" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir);
        const auto path = dir / (b.id + "_bfs.json");
        if (const std::string e = bf::writeBfFile(path, bfs, "LS", meaning); !e.empty()) fail(e);
        written = path;
      }
      params["allocation"] = "file";
      params["bf_file"] = std::filesystem::absolute(*written).string();
    }
    if (src && r == "act") {
      const Json I_R = moduleOf(S + "act").param("interval_ranges")->value();
      if (b.ls == ls::Strategy::accelerating) {  // eqs. 6.11-6.12
        Json scaled = I_R;
        for (auto& row : scaled)
          for (auto& g : row) g = g.get<double>() * f_accel();
        params["interval_ranges"] = scaled;
      } else {
        params["interval_ranges"] = I_R;  // LS-freeing keeps I_R
      }
    }
    if (src && r == "learner") {  // section 6.6.2: a transfer starts from a converged policy
      params["tau0"] = transfer_tau0();
      params["tau_decay"] = transfer_tau_decay();
    }
    graph()->post(AddModule{B + role, tm.typeName(), params});
  }
  // The template's own links, and those from the space's DoF node, for the new modules.
  auto map = [&](const PortBase& p, std::string& out) {
    const std::string& owner = p.owner().id();
    for (const char* role : kRoles)
      if (owner == T + role) {
        out = B + role + "." + p.name();
        return true;
      }
    if (owner == T + "dof") {
      out = p.label();
      return true;
    }
    return false;
  };
  for (const Link& l : graph()->links()) {
    std::string from, to;
    if (map(*l.from, from) && map(*l.to, to) && (from.rfind(B, 0) == 0 || to.rfind(B, 0) == 0))
      graph()->post(Connect{from, to});
  }
}

void LSFusionNode::postActivation(const ls::Behavior& b, bool connect) {
  const std::string B = behaviorPrefix(b);
  const std::string d = templatePrefix(b.space) + "dof";
  const std::string me = id();
  const std::pair<std::string, std::string> links[] = {
      {me + ".behavior_step", B + "act.control_step"},
      {me + ".behavior_start", B + "learner.episode_start"},
      {me + ".behavior_end", B + "learner.episode_end"},
      {B + "learner.action", loop() + ".action"},
      {B + "act.action_end", task() + ".action_end"},
      {task() + ".reward", B + "learner.reward"},
      {B + "act.command", d + ".command"},
      {d + ".whole_command", robot() + ".command"},
      {B + "act.command", task() + ".command"},
  };
  for (const auto& [from, to] : links) {
    if (connect)
      graph()->post(Connect{from, to});
    else
      graph()->post(Disconnect{from, to});
  }
}

void LSFusionNode::onEpisodeStart(const EpisodeInfo& e) {
  if (!to_init_.empty()) {
    if (const ls::Behavior* b = fusion_->find(to_init_)) transferWires(*b);
    to_init_.clear();
  }
  behavior_start.emit(e);
}

void LSFusionNode::transferWires(const ls::Behavior& b) {
  const ls::Behavior* src = fusion_->find(b.src);
  if (!src) fail("behavior " + b.id + ": its source " + b.src + " is gone");
  fa::WireFitting* from = wireFittingOf(moduleOf(behaviorPrefix(*src) + "q"));
  fa::WireFitting* to = wireFittingOf(moduleOf(behaviorPrefix(b) + "q"));
  if (!from || !to) fail("behavior " + b.id + ": its `q` is not a WireFitting node");
  ls::WirePolicy w;
  for (int i = 0; i < from->wireCount(); ++i) {
    w.theta.emplace_back(from->theta(i));
    w.U.emplace_back(from->controlVector(i));
  }
  if (b.ls == ls::Strategy::accelerating) {
    w = ls::accelerate(w, f_accel());
  } else {
    const Eigen::MatrixXd& C_src = *matrixPort(templatePrefix(src->space) + "dof", kCoupling);
    const Eigen::MatrixXd& C_dest = *matrixPort(templatePrefix(b.space) + "dof", kCoupling);
    w = ls::freeWires(w, ls::commandFreeing(C_src, C_dest));
  }
  if (to->wireCount() != static_cast<int>(w.U.size()) || w.U.empty() ||
      to->featureSize() != from->featureSize() || to->controlVector(0).size() != w.U[0].size())
    fail("behavior " + b.id + " has " + std::to_string(to->wireCount()) +
         " wires where its source " + src->id + " gives " + std::to_string(w.U.size()));
  for (int i = 0; i < to->wireCount(); ++i) {
    to->theta(i) = w.theta[i];
    to->controlVector(i) = w.U[i];
  }
}

void LSFusionNode::onEpisodeEnd(const EpisodeResult& r) {
  last_R_ = ls::episodePerformance(r.total_return, r.sim_time);
  if (fusion_->current()) fusion_->endEpisode(last_R_);
  behavior_end.emit(r);
}

void LSFusionNode::saveState(Json& s) const {
  Json behaviors = Json::array();
  int current = -1;
  for (std::size_t i = 0; i < fusion_->behaviors().size(); ++i) {
    const ls::Behavior& b = fusion_->behaviors()[i];
    if (&b == fusion_->current()) current = static_cast<int>(i);
    behaviors.push_back({{"id", b.id},
                         {"task", b.task},
                         {"ls", std::string(ls::strategyName(b.ls))},
                         {"space", b.space},
                         {"src", b.src},
                         {"lineage", b.lineage},
                         {"stats", statsJson(b.stats)},
                         {"episodes", b.episodes}});
  }
  s["behaviors"] = behaviors;
  s["current"] = current;
  s["next_id"] = fusion_->nextId();
  s["active"] = active_;
  s["selected"] = selected_;
  s["last_R"] = last_R_;
}

void LSFusionNode::loadState(const Json& s) {
  std::vector<ls::Behavior> behaviors;
  for (const Json& j : s.at("behaviors")) {
    ls::Behavior b;
    b.id = j.at("id");
    b.task = j.at("task");
    b.ls = strategyOf(j.at("ls"));
    b.space = j.at("space");
    b.src = j.at("src");
    b.lineage = j.at("lineage");
    b.stats.mean = j.at("stats").at("mean");
    b.stats.mean_square = j.at("stats").at("mean_square");
    b.stats.sigma_max = j.at("stats").at("sigma_max");
    b.episodes = j.at("episodes");
    behaviors.push_back(std::move(b));
  }
  fusion_->restore(std::move(behaviors), s.at("current"), s.at("next_id"));
  active_ = s.at("active");
  selected_ = s.at("selected");
  last_R_ = s.at("last_R");
  count_ = static_cast<int>(fusion_->behaviors().size());
  to_init_.clear();
}

}  // namespace skygraph
