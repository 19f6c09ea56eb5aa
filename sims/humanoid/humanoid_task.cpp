#include "sims/humanoid/humanoid_task.h"

#include <Eigen/Geometry>
#include <cmath>

#include "sims/humanoid/dof_config.h"
#include "sims/humanoid/humanoid_model.h"

namespace skygraph {

namespace w = humanoid::whole;

std::vector<ConfigProblem> HumanoidTaskNode::configure() {
  kind_ = task() == "turning"         ? Kind::turning
          : task() == "crawling_4dof" ? Kind::crawling_4dof
                                      : Kind::crawling;
  head_penalty_ = head_penalty() >= 0 ? head_penalty() : kind_ == Kind::turning ? 0.1 : 4.0;
  return {};
}

void HumanoidTaskNode::reset() {
  time_ = return_ = paid_this_action_ = 0.0;
  ended_ = false;
}

void HumanoidTaskNode::onEpisodeStart(const EpisodeInfo&) {
  reset();
  const Eigen::VectorXd& x = state.get();
  if (x.size() != humanoid::kStateDim)
    fail("state has " + std::to_string(x.size()) + " values, not the Humanoid's " +
         std::to_string(humanoid::kStateDim));
  last_position_ = x.segment<3>(w::kPosition);
}

// The integral of r_mv - r_rt - r_sc over one step. The forward terms use the body's
// displacement, which is the exact integral of its velocity over the step.
double HumanoidTaskNode::rate(const Eigen::VectorXd& x, double dt) const {
  const Eigen::Vector3d p = x.segment<3>(w::kPosition);
  const Eigen::Vector3d v = x.segment<3>(w::kVelocity);
  const Eigen::Vector3d omega = x.segment<3>(w::kAngularVelocity);
  const Eigen::Vector3d dp = p - last_position_;
  const double u_norm = command.linked() ? command.get().norm() : 0.0;
  const double r_sc = step_cost() * u_norm * dt;
  switch (kind_) {
    case Kind::crawling:
      return 50.0 * dp.x() - r_sc;  // eqs. 2.16-2.18
    case Kind::turning:            // eqs. 2.19-2.21
      return 2.5 * omega.z() * dt - r_sc - 0.5 * v.head<2>().norm() * dt;
    case Kind::crawling_4dof: {  // eqs. 4.31-4.34
      const Eigen::Quaterniond q(x[w::kQuaternion], x[w::kQuaternion + 1], x[w::kQuaternion + 2],
                                 x[w::kQuaternion + 3]);
      const Eigen::Vector3d e_z = q.normalized().toRotationMatrix().col(2);
      return 50.0 * (dp.x() * e_z.x() + dp.y() * e_z.y()) - 5.0 * std::abs(omega.z()) * dt - r_sc;
    }
  }
  return 0.0;
}

void HumanoidTaskNode::onControlStep(const StepInfo& step) {
  if (ended_) return;
  const Eigen::VectorXd& x = state.get();
  double r = rate(x, step.dt);
  last_position_ = x.segment<3>(w::kPosition);
  // r_fd: once per action, the larger penalty if both links touch within one action.
  const double fall = body_contact.get() ? body_penalty() : head_contact.get() ? head_penalty_ : 0.0;
  if (fall > paid_this_action_) {
    r -= fall - paid_this_action_;
    paid_this_action_ = fall;
  }
  if (!std::isfinite(r)) {
    // The Humanoid ends an unstable episode itself; a NaN must never reach the learner.
    ended_ = true;
    end.emit({"unstable"});
    return;
  }
  time_ += step.dt;
  return_ += r;
  reward.emit(r);
  if (return_ < min_return()) {
    ended_ = true;
    end.emit({"low_return"});
  } else if (time_ > max_time() - 1e-9) {
    ended_ = true;
    end.emit({"max_time"});
  }
}

void HumanoidTaskNode::onSimEnd(const EpisodeEnd&) {
  if (ended_) return;
  ended_ = true;
  return_ -= unstable_penalty();
  reward.emit(-unstable_penalty());
}

void HumanoidTaskNode::saveState(Json& s) const {
  s = {{"time", time_}, {"return", return_}, {"paid", paid_this_action_}, {"ended", ended_},
       {"last_position", {last_position_.x(), last_position_.y(), last_position_.z()}}};
}

void HumanoidTaskNode::loadState(const Json& s) {
  time_ = s.at("time");
  return_ = s.at("return");
  paid_this_action_ = s.at("paid");
  ended_ = s.at("ended");
  for (int i = 0; i < 3; ++i) last_position_[i] = s.at("last_position").at(i);
}

}  // namespace skygraph
