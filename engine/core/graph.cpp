#include "engine/core/graph.h"

#include <algorithm>
#include <functional>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "engine/core/link_check.h"
#include "engine/run/atomic_file.h"
#include "engine/run/run_directory.h"

namespace skygraph {

bool splitPortLabel(std::string_view label, std::string& node, std::string& port) {
  const auto dot = label.rfind('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == label.size()) return false;
  node = std::string(label.substr(0, dot));
  port = std::string(label.substr(dot + 1));
  return true;
}

bool isValidNodeId(std::string_view id) {
  if (id.empty() || id.size() > 200 || id.front() == '/' || id.back() == '/') return false;
  for (char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '/';
    if (!ok) return false;
  }
  return id.find("//") == std::string_view::npos;
}

Graph::Graph(const NodeRegistry& registry, std::uint64_t seed) : registry_(registry), seed_(seed) {}

Graph::~Graph() {
  // Unlink first so that no port points into a module already destroyed.
  for (auto it = links_.rbegin(); it != links_.rend(); ++it) PortBase::unlink(*it->from, *it->to);
  links_.clear();
}

void Graph::reseed(std::uint64_t seed) {
  seed_ = seed;
  for (auto& m : modules_) m->rng_ = Rng::forModule(seed_, m->id());
}

Module& Graph::add(std::unique_ptr<Module> module, const std::string& id) {
  module->id_ = id;
  module->graph_ = this;
  module->rng_ = Rng::forModule(seed_, id);
  modules_.push_back(std::move(module));
  by_id_[id] = modules_.back().get();
  return *modules_.back();
}

Module* Graph::find(std::string_view id) const {
  const auto it = by_id_.find(std::string(id));
  return it == by_id_.end() ? nullptr : it->second;
}

void Graph::remove(std::string_view id) {
  Module* m = find(id);
  if (!m) return;
  for (auto it = links_.begin(); it != links_.end();) {
    if (&it->from->owner() == m || &it->to->owner() == m) {
      PortBase::unlink(*it->from, *it->to);
      it = links_.erase(it);
    } else {
      ++it;
    }
  }
  by_id_.erase(m->id());
  std::erase_if(modules_, [m](const auto& p) { return p.get() == m; });
}

PortBase* Graph::findPort(std::string_view label) const {
  std::string node, port;
  if (!splitPortLabel(label, node, port)) return nullptr;
  Module* m = find(node);
  return m ? m->port(port) : nullptr;
}

std::optional<std::string> Graph::connect(PortBase& from, PortBase& to) {
  // Through the shorter peer list: a signal may feed 100,000 slots, each slot has a few links.
  const bool via_to = to.peers().size() <= from.peers().size();
  const auto& peers = via_to ? to.peers() : from.peers();
  if (std::find(peers.begin(), peers.end(), via_to ? &from : &to) != peers.end())
    return "'" + from.label() + "' and '" + to.label() + "' are already linked";
  LinkEnd f{from.label(), &from.spec(), static_cast<int>(from.peers().size())};
  LinkEnd t{to.label(), &to.spec(), static_cast<int>(to.peers().size())};
  if (auto err = checkLink(f, t)) return err;
  PortBase::link(from, to);
  links_.push_back({&from, &to});
  return std::nullopt;
}

std::optional<std::string> Graph::connect(std::string_view from, std::string_view to) {
  PortBase* f = findPort(from);
  if (!f) return "no port '" + std::string(from) + "'";
  PortBase* t = findPort(to);
  if (!t) return "no port '" + std::string(to) + "'";
  return connect(*f, *t);
}

bool Graph::disconnect(std::string_view from, std::string_view to) {
  PortBase* f = findPort(from);
  PortBase* t = findPort(to);
  for (auto it = links_.begin(); it != links_.end(); ++it) {
    if (it->from == f && it->to == t) {
      PortBase::unlink(*f, *t);
      links_.erase(it);
      return true;
    }
  }
  return false;
}

void Graph::post(StructureChange change) {
  std::lock_guard lock(pending_mutex_);
  pending_.push_back(std::move(change));
  has_pending_.store(true, std::memory_order_release);
}

bool Graph::hasPending() const { return has_pending_.load(std::memory_order_acquire); }

void Graph::applyPending(const Module* running) {
  if (!hasPending()) return;
  std::vector<StructureChange> changes;
  {
    std::lock_guard lock(pending_mutex_);
    changes.swap(pending_);
    has_pending_.store(false, std::memory_order_release);
  }
  running_ = running;
  // Modules added by one batch are reset after its links are made, sources first, as at the
  // start of a run: a learner added with its approximator sizes itself from what it is linked to.
  std::vector<std::string> added;
  batch_added_ = &added;
  for (const auto& c : changes) apply(c);
  batch_added_ = nullptr;
  running_ = nullptr;
  std::unordered_set<const Module*> subset;
  for (const std::string& id : added)
    if (const Module* m = find(id)) subset.insert(m);  // unless removed later in the batch
  if (!subset.empty()) resetInOrder(&subset);
}

namespace {

Json changeEvent(const StructureChange& c) {
  return std::visit(
      [](const auto& x) -> Json {
        using X = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<X, AddModule>)
          return {{"type", "add_module"}, {"id", x.id}, {"node_type", x.type}, {"params", x.params}};
        else if constexpr (std::is_same_v<X, RemoveModule>)
          return {{"type", "remove_module"}, {"id", x.id}};
        else if constexpr (std::is_same_v<X, Connect>)
          return {{"type", "connect"}, {"from", x.from}, {"to", x.to}};
        else
          return {{"type", "disconnect"}, {"from", x.from}, {"to", x.to}};
      },
      c);
}

}  // namespace

std::optional<std::string> Graph::apply(const StructureChange& change) {
  std::optional<std::string> err = std::visit(
      [this](const auto& x) -> std::optional<std::string> {
        using X = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<X, AddModule>) {
          if (!isValidNodeId(x.id)) return "invalid node id '" + x.id + "'";
          if (find(x.id)) return "a node with id '" + x.id + "' exists already";
          auto m = registry_.create(x.type);
          if (!m) return "unknown node type '" + x.type + "'";
          if (!x.params.is_object()) return "params of '" + x.id + "' must be an object";
          for (const auto& [name, value] : x.params.items()) {
            ParamBase* p = m->param(name);
            if (!p) return "node '" + x.id + "' (" + x.type + ") has no parameter '" + name + "'";
            if (auto e = p->set(value)) return "node '" + x.id + "': parameter '" + name + "': " + *e;
          }
          for (ParamBase* p : m->params())
            if (p->spec().limits.required && !p->isSet())
              return "node '" + x.id + "': missing required parameter '" + p->name() + "'";
          const auto problems = m->configure();
          if (!problems.empty()) {
            const ConfigProblem& pr = problems.front();
            return "node '" + x.id + "'" +
                   (pr.param.empty() ? "" : ": parameter '" + pr.param + "'") + ": " + pr.message;
          }
          Module& added = add(std::move(m), x.id);
          if (batch_added_)
            batch_added_->push_back(added.id());
          else
            added.reset();
          return std::nullopt;
        } else if constexpr (std::is_same_v<X, RemoveModule>) {
          const Module* m = find(x.id);
          if (!m) return "no node '" + x.id + "' to remove";
          if (m == running_)
            return "'" + x.id + "' is running the graph: it cannot be removed while the run "
                   "goes on (stop the run first)";
          remove(x.id);
          return std::nullopt;
        } else if constexpr (std::is_same_v<X, Connect>) {
          return connect(x.from, x.to);
        } else {
          if (!disconnect(x.from, x.to)) return "no link '" + x.from + "' -> '" + x.to + "'";
          return std::nullopt;
        }
      },
      change);
  Json ev = changeEvent(change);
  if (err) {
    ev["refused"] = *err;
  }
  publish(std::move(ev));
  return err;
}

void Graph::addListener(GraphListener* l) { listeners_.push_back(l); }
void Graph::removeListener(GraphListener* l) { std::erase(listeners_, l); }

void Graph::publish(Json event) {
  event["episode"] = episode_;
  event["step"] = step_;
  for (GraphListener* l : listeners_) l->onGraphEvent(event);
}

void Graph::publishWarning(const Module& m, const std::string& message) {
  publish({{"type", "warning"}, {"module", m.id()}, {"message", message}});
}

void Graph::publishNote(const Module& m, const std::string& message) {
  publish({{"type", "note"}, {"module", m.id()}, {"message", message}});
}

void Graph::resetAll() { resetInOrder(nullptr); }

void Graph::resetInOrder(const std::unordered_set<const Module*>* only) {
  // Depth-first over data links, sources first; a cycle of pulls falls back to file order. With
  // an explicit stack, so that a chain of 100,000 modules cannot overflow the call stack.
  std::unordered_map<const Module*, size_t> index;
  index.reserve(modules_.size());
  for (size_t i = 0; i < modules_.size(); ++i) index[modules_[i].get()] = i;
  std::vector<int> state(modules_.size(), 0);  // 0 new, 1 in progress, 2 done
  struct Frame {
    size_t module;
    size_t port = 0;
    size_t peer = 0;
  };
  std::vector<Frame> stack;
  auto chosen = [only](const Module* m) { return !only || only->contains(m); };
  for (size_t root = 0; root < modules_.size(); ++root) {
    if (state[root] != 0 || !chosen(modules_[root].get())) continue;
    state[root] = 1;
    stack.push_back({root});
    while (!stack.empty()) {
      Frame& f = stack.back();
      const auto& ports = modules_[f.module]->ports();
      std::optional<size_t> source;  // a module this one pulls from, not reset yet
      while (f.port < ports.size() && !source) {
        PortBase* p = ports[f.port];
        if (p->kind() != PortKind::DataIn || f.peer >= p->peers().size()) {
          ++f.port;
          f.peer = 0;
          continue;
        }
        const auto it = index.find(&p->peers()[f.peer++]->owner());
        if (it != index.end() && state[it->second] == 0 && chosen(it->first)) source = it->second;
      }
      if (source) {
        // Pushed only once `f` is no longer used: the push may move every frame.
        state[*source] = 1;
        stack.push_back({*source});
        continue;
      }
      const size_t done = f.module;
      stack.pop_back();
      modules_[done]->reset();
      state[done] = 2;
    }
  }
}

std::optional<std::string> runOutputProblem(const std::string& name) {
  const std::filesystem::path p(name);
  if (name.empty() || p.is_absolute() || p.has_root_name())
    return "'" + name + "' must be a relative path inside the run directory";
  const std::filesystem::path normal = p.lexically_normal();
  for (const auto& part : normal)
    if (part == "..") return "'" + name + "' leaves the run directory";
  if (normal.empty() || *normal.begin() == "." || normal.filename().empty() ||
      isRunDirectoryName(normal.begin()->string()))
    return "'" + name +
           "' is a file or folder of the run itself (graph.json, run.json, "
           "episodes.csv, events.jsonl, checkpoints/, run.lock); choose another name";
  return std::nullopt;
}

std::optional<std::filesystem::path> Graph::outputPath(const std::string& relative,
                                                       std::string& why) const {
  if (run_dir_.empty()) {
    why = "there is no run directory to write '" + relative + "' into";
    return std::nullopt;
  }
  if (auto problem = runOutputProblem(relative)) {
    why = *problem;
    return std::nullopt;
  }
  return run_dir_ / std::filesystem::path(relative).lexically_normal();
}

std::optional<std::filesystem::path> Graph::writeOutput(const std::string& relative,
                                                        std::string_view data,
                                                        std::string& why) const {
  auto path = outputPath(relative, why);
  if (!path) return std::nullopt;
  const std::string e =
      writeFileBeneath(run_dir_, std::filesystem::path(relative).lexically_normal().string(), data);
  if (!e.empty()) {
    why = e;
    return std::nullopt;
  }
  return path;
}

Json Graph::structure() const {
  Json nodes = Json::array();
  for (const auto& m : modules_) {
    Json params = Json::object();
    for (ParamBase* p : m->params()) params[p->name()] = p->value();
    Json node = {{"id", m->id()}, {"type", m->typeName()}, {"params", std::move(params)}};
    if (!m->inputDirectory().empty())
      node["input_dir"] = std::filesystem::absolute(m->inputDirectory()).lexically_normal().string();
    nodes.push_back(std::move(node));
  }
  Json links = Json::array();
  for (const Link& l : links_) links.push_back({{"from", l.from->label()}, {"to", l.to->label()}});
  return {{"nodes", std::move(nodes)}, {"links", std::move(links)}};
}

}  // namespace skygraph
