#include "sims/maze2d/maze2d_node.h"

#include <cmath>

namespace skygraph {

maze2d::Layout Maze2D::chosenLayout() const {
  maze2d::Layout l = maze2d::shippedLayout(layout());
  if (walls().rows() > 0) {
    l.walls.clear();
    for (Eigen::Index i = 0; i < walls().rows(); ++i)
      l.walls.push_back({Eigen::Vector2d(walls()(i, 0), walls()(i, 1)),
                         Eigen::Vector2d(walls()(i, 2), walls()(i, 3))});
  }
  if (open_plane()) l.walls.clear();
  if (start().size() == 2) l.start = start();
  if (goal().size() == 2) l.goal = goal();
  l.goal_radius = goal_radius();
  return l;
}

std::vector<ConfigProblem> Maze2D::configure() {
  const auto layouts = maze2d::shippedLayouts();
  if (!layouts.count(layout())) {
    std::string known;
    for (const auto& [k, v] : layouts) known += (known.empty() ? "" : ", ") + std::to_string(k);
    return {{"layout", "no layout " + std::to_string(layout()) + " (known: " + known + ")"}};
  }
  std::vector<ConfigProblem> problems;
  if (walls().rows() > 0 && walls().cols() != 4)
    problems.push_back({"walls", "each wall is a row [x1, y1, x2, y2], not " +
                                     std::to_string(walls().cols()) + " numbers"});
  if (start().size() != 0 && start().size() != 2)
    problems.push_back({"start", "must be [x1, x2] or empty"});
  if (goal().size() != 0 && goal().size() != 2)
    problems.push_back({"goal", "must be [x1, x2] or empty"});
  if (!problems.empty()) return problems;
  // The layout's own check, each problem pinned on the parameter it concerns.
  for (const std::string& p : chosenLayout().validate()) {
    std::string param = "layout";
    if (p.rfind("wall", 0) == 0) param = walls().rows() > 0 ? "walls" : "layout";
    if (p.rfind("start", 0) == 0) param = start().size() ? "start" : "layout";
    if (p.rfind("goal", 0) == 0) param = p.find("radius") != std::string::npos ? "goal_radius"
                                         : goal().size()                     ? "goal"
                                                                             : "layout";
    problems.push_back({param, p});
  }
  if (problems.empty()) {
    maze2d::WorldOptions o;
    o.max_time = max_time();
    o.windless = windless();
    world_ = std::make_unique<maze2d::World>(chosenLayout(), o);
  }
  return problems;
}

void Maze2D::reset() {
  world_->reset();
  x_ = world_->x();
}

void Maze2D::onEpisodeStart(const EpisodeInfo&) {
  world_->reset();
  x_ = world_->x();
}

void Maze2D::onControlStep(const StepInfo& step) {
  if (std::fabs(step.dt - world_->options().time_step) > 1e-12)
    fail("Maze2D's dynamics are defined for control steps of 0.01 s (appendix B); the "
         "EpisodeLoop's dt is " + std::to_string(step.dt));
  const Eigen::VectorXd& u = command.get();
  if (u.size() != 2) fail("command has " + std::to_string(u.size()) + " elements, not 2");
  if (!u.allFinite()) fail("command is not finite");
  const maze2d::StepResult r = world_->step(Eigen::Vector2d(u[0], u[1]));
  x_ = world_->x();
  reward.emit(r.reward);
  if (r.reached_goal)
    end.emit({"goal"});
  else if (r.out_of_plane)
    end.emit({"out_of_plane"});
  else if (r.timed_out)
    end.emit({"max_time"});
}

void Maze2D::saveState(Json& s) const { s["x"] = toJson(x_); }

void Maze2D::loadState(const Json& s) {
  // Checkpoints fall between episodes, where the world is reset at the next start anyway.
  if (auto err = fromJson(s.at("x"), x_)) fail("checkpoint: " + *err);
}

}  // namespace skygraph
