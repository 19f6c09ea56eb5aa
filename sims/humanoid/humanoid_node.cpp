#include "sims/humanoid/humanoid_node.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <stdexcept>

namespace skygraph {

void HumanoidNode::reset() {
  humanoid::HumanoidOptions o;
  o.quick_step = stepper() == "quick";
  o.quick_step_iterations = solver_iterations();
  o.filter_contacts = fall_contact() == "filtered";
  o.torque_limit = torque_limit();
  model_ = std::make_unique<humanoid::HumanoidModel>(o);
  placeAtStart();
  publish();
}

void appendHumanoidScene(const humanoid::HumanoidModel& model, render::Scene& scene) {
  for (const humanoid::Shape& s : model.shapes()) {
    render::Shape r;
    r.kind = s.kind == humanoid::Shape::Kind::box       ? render::Shape::Box
             : s.kind == humanoid::Shape::Kind::capsule ? render::Shape::Capsule
                                                        : render::Shape::Sphere;
    for (int i = 0; i < 3; ++i) {
      r.size[static_cast<size_t>(i)] = s.size[i];
      r.position[static_cast<size_t>(i)] = s.position[i];
    }
    for (int i = 0; i < 9; ++i) r.rotation[static_cast<size_t>(i)] = s.rotation(i / 3, i % 3);
    // The body and head a little darker, so the robot's front reads at a glance.
    if (s.link <= 1) r.color = {0.55f, 0.6f, 0.7f};
    scene.shapes.push_back(r);
  }
  // The camera follows the body at a fixed height, so a crawl stays in the picture.
  const Eigen::VectorXd x = model.state();
  scene.follow = {x[0], x[1], 0.12};
  scene.view_distance = 0.9;  // the 0.33 m robot fills the frame
  scene.grid_spacing = 0.1;
}

void HumanoidNode::appendScene(render::Scene& scene) const { appendHumanoidScene(*model_, scene); }

void HumanoidNode::publish() {
  state_ = model_->state();
  body_contact_ = model_->bodyContact();
  head_contact_ = model_->headContact();
}

// Lying face down, the head along +x (the crawling direction), its lowest point 1 mm above the
// ground so that it settles without a drop. "lying" is SkyAI's 4-DoF start (humanoid01.md): the
// body tilted 83.5 degrees, arms raised past the head and bent, knees bent; "lying_flat" the
// standing pose turned by 90 degrees.
void HumanoidNode::placeAtStart() {
  model_->reset();
  if (start_pose() == "standing") return;
  const bool flat = start_pose() == "lying_flat";
  Eigen::VectorXd q = Eigen::VectorXd::Zero(humanoid::kJointCount);
  if (!flat) {
    q[1] = q[4] = 2.596;    // shoulders
    q[3] = q[6] = 0.432;    // elbows
    q[9] = q[14] = -0.647;  // knees
    q[10] = q[15] = 0.199;  // ankles
  }
  const double tilt = flat ? M_PI / 2 : 83.5 * M_PI / 180;
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
  placement.linear() = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
  model_->reset(placement, q);
  double lowest = std::numeric_limits<double>::infinity();
  for (const humanoid::Shape& s : model_->shapes()) {
    double down = 0;  // how far the shape reaches below its center
    if (s.kind == humanoid::Shape::Kind::box)
      down = 0.5 * (s.rotation.row(2).cwiseAbs().dot(s.size));
    else if (s.kind == humanoid::Shape::Kind::capsule)
      down = s.size[0] + 0.5 * s.size[1] * std::abs(s.rotation(2, 2));
    else
      down = s.size[0];
    lowest = std::min(lowest, s.position.z() - down);
  }
  placement.pretranslate(Eigen::Vector3d(0, 0, 0.001 - lowest));
  model_->reset(placement, q);
}

void HumanoidNode::onEpisodeStart(const EpisodeInfo&) {
  placeAtStart();
  ended_ = false;
  publish();
}

void HumanoidNode::onControlStep(const StepInfo& step) {
  if (ended_) return;
  if (command.linked()) {
    const Eigen::VectorXd& u = command.get();
    if (u.size() != humanoid::kJointCount)
      fail("command has " + std::to_string(u.size()) + " elements, not " +
           std::to_string(humanoid::kJointCount));
    if (command_mode() == "torque")
      model_->setTorques(u);
    else
      model_->setTargets(u);
  }
  model_->step(step.dt);
  publish();
  if (model_->unstable()) {
    // The state of an unstable step is not for learning from: the episode ends here.
    ended_ = true;
    warn("the simulation became unstable at t = " + formatNumber(model_->time()) +
         " s (a joint far past its stop or exploding velocities); the episode ends");
    end.emit({"unstable"});
  }
}

}  // namespace skygraph
