#include "sims/bioloid/bioloid_node.h"

#include <cmath>
#include <string>

#include "drivers/dynamixel/bus.h"
#include "engine/run/operator_controls.h"

namespace skygraph {

Eigen::VectorXd BioloidNode::startPose() {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(bioloid::kJointCount);
  q[0] = -M_PI / 9;
  q[1] = M_PI / 9;
  return q;
}

std::vector<ConfigProblem> BioloidNode::configure() {
  std::vector<ConfigProblem> problems;
  bus_.reset();
  if (connection() == "port") {
    if (port().empty()) {
      problems.push_back({"port", "is empty: connection \"port\" needs the servo bus's serial "
                                  "port (/dev/ttyUSB0 for a USB2Dynamixel, or the pty of "
                                  "skygraph-busim)"});
    } else {
      // Opened here, so that a missing or busy port, a wrong baud rate or a servo missing from
      // the bus is refused at load, naming the parameter, before any episode starts.
      try {
        bus_ = std::make_unique<bioloid::BioloidBus>(port(), baud(), sensor_id(), ir_range(),
                                                      reply_timeout());
        armOperatorControls();
      } catch (const bioloid::BusRefusal& e) {
        problems.push_back({e.param(), e.what()});
      }
    }
  } else if (connection() != "simulation") {
    problems.push_back({"connection", "unknown connection \"" + connection() +
                                          "\": \"simulation\" (the ODE King Spider) or "
                                          "\"port\" (the servo bus at `port`)"});
  }
  const Eigen::VectorXd& q = start_angles();
  if (q.size() != bioloid::kJointCount) {
    problems.push_back({"start_angles", "has " + std::to_string(q.size()) +
                                            " values; the King Spider has 18 joints"});
  } else {
    for (int j = 0; j < bioloid::kJointCount; ++j) {
      const bioloid::JointRange r = bioloid::SpiderModel::jointRange(j);
      if (!std::isfinite(q[j]) || q[j] < r.lo - 1e-9 || q[j] > r.hi + 1e-9)
        problems.push_back(
            {"start_angles", "q" + std::to_string(j + 1) + " = " + formatNumber(q[j]) +
                                 " rad is outside its limits [" + formatNumber(r.lo) + ", " +
                                 formatNumber(r.hi) + "]"});
    }
  }
  if (ir_range() <= wall_distance())
    problems.push_back({"ir_range", "is " + formatNumber(ir_range()) +
                                        " m, not beyond the wall's " +
                                        formatNumber(wall_distance()) +
                                        " m: the sensor would not "
                                        "see the wall at the start"});
  return problems;
}

void BioloidNode::reset() {
  bioloid::SpiderOptions o;
  o.quick_step = stepper() == "quick";
  o.quick_step_iterations = solver_iterations();
  // The robot starts with its body centre at the origin, the sensor wall_distance from the wall.
  o.wall_x = bioloid::kSensorForward + wall_distance();
  o.ir_max = ir_range();
  model_ = std::make_unique<bioloid::SpiderModel>(o);
  placeAtStart();
}

void BioloidNode::placeAtStart() {
  model_->reset(start_angles());
  ended_ = false;
  clamp_warned_.assign(bioloid::kJointCount, false);
  if (bus_) {
    try {
      const bioloid::BusReading r = bus_->start(start_angles());
      filter_.reset(r.distance / ir_unit());
      publishBus(r);
    } catch (const dynamixel::BusError& e) {
      bus_->torqueOff();
      fail(std::string("at the start of an episode on ") + bus_->port() + ": " + e.what() +
           "; torque off was sent to all servos");
    }
    return;
  }
  filter_.reset(model_->irDistance() / ir_unit());
  publish();
}

void BioloidNode::publishBus(const bioloid::BusReading& r) {
  model_->reset(r.q);  // the robot view shows the measured pose
  q_ = r.q;
  distance_ = r.distance / ir_unit();
  d_ir_ = filter_.distance();
  v_ir_ = filter_.velocity();
  wall_contact_ = r.obstacle;
}

void BioloidNode::stepOnBus(const StepInfo& step) {
  if (emergencyStopRequested()) {
    bus_->torqueOff();
    ended_ = true;
    end.emit({"emergency_stop"});
    return;
  }
  Eigen::VectorXd goals = q_;  // nothing commanded: the pose holds
  if (command.linked() && command.get().size() != 0) {
    if (command.get().size() != bioloid::kJointCount)
      fail("command has " + std::to_string(command.get().size()) + " elements, not 18");
    goals = command.get();
  }
  bioloid::BusReading r;
  std::vector<std::string> clamped;
  try {
    r = bus_->cycle(goals, step.dt, pace(), clamped);
  } catch (const dynamixel::BusError& e) {
    bus_->torqueOff();
    fail(std::string("on ") + bus_->port() + " at t = " + formatNumber(step.time) + " s: " +
         e.what() + "; torque off was sent to all servos and the run stops");
  }
  // A target outside the limits was clamped: said once per joint and episode, as a policy that
  // pushes a joint to its limit does so every cycle.
  for (const std::string& w : clamped)
    for (int j = 0; j < bioloid::kJointCount; ++j)
      if (!clamp_warned_[j] && w.find("q" + std::to_string(j + 1) + " ") != std::string::npos) {
        clamp_warned_[j] = true;
        warn(w);
      }
  filter_.update(r.distance / ir_unit(), step.dt);
  publishBus(r);
  if (takeOperatorEndEpisode()) {
    ended_ = true;
    end.emit({"operator"});
  }
}

void BioloidNode::publish() {
  q_ = model_->jointAngles();
  distance_ = model_->irDistance() / ir_unit();
  d_ir_ = filter_.distance();
  v_ir_ = filter_.velocity();
  wall_contact_ = model_->wallContact();
}

void BioloidNode::onEpisodeStart(const EpisodeInfo&) {
  placeAtStart();
}

void BioloidNode::onControlStep(const StepInfo& step) {
  if (ended_) return;
  if (bus_) return stepOnBus(step);
  if (command.linked()) {
    const Eigen::VectorXd& u = command.get();
    // An action node sends an empty command before its first action: the pose holds.
    if (u.size() != 0) {
      if (u.size() != bioloid::kJointCount)
        fail("command has " + std::to_string(u.size()) + " elements, not 18");
      model_->setTargets(u);
    }
  }
  model_->step(step.dt);
  filter_.update(model_->irDistance() / ir_unit(), step.dt);
  publish();
  if (model_->unstable()) {
    ended_ = true;
    warn("the simulation became unstable at t = " + formatNumber(model_->time()) +
         " s; the episode ends");
    end.emit({"unstable"});
  }
}

void appendSpiderScene(const bioloid::SpiderModel& model, render::Scene& scene) {
  auto add = [&scene](const bioloid::Shape& s, std::array<float, 3> color) {
    render::Shape r;
    r.kind = s.kind == bioloid::Shape::Kind::box ? render::Shape::Box : render::Shape::Capsule;
    for (int i = 0; i < 3; ++i) {
      r.size[static_cast<size_t>(i)] = s.size[i];
      r.position[static_cast<size_t>(i)] = s.position[i];
    }
    for (int i = 0; i < 9; ++i) r.rotation[static_cast<size_t>(i)] = s.rotation(i / 3, i % 3);
    r.color = color;
    scene.shapes.push_back(r);
  };
  // The body blue-gray as the humanoid's, the servos of the legs dark as the AX-12's case, the
  // wall a warm white so that it reads apart from the ground.
  for (const bioloid::Shape& s : model.shapes())
    add(s, s.link == bioloid::kBodyLink              ? std::array<float, 3>{0.55f, 0.6f, 0.7f}
           : s.kind == bioloid::Shape::Kind::capsule ? std::array<float, 3>{0.7f, 0.7f, 0.7f}
                                                     : std::array<float, 3>{0.3f, 0.3f, 0.32f});
  add(model.wallShape(), {0.85f, 0.75f, 0.6f});
  const Eigen::Vector3d p = model.bodyPosition();
  scene.follow = {p.x(), p.y(), 0.05};
  scene.view_distance = 0.8;  // the 0.35 m wide spider fills the frame
  scene.grid_spacing = 0.1;
}

void BioloidNode::appendScene(render::Scene& scene) const {
  appendSpiderScene(*model_, scene);
}

}  // namespace skygraph
