// The ROBOTIS Bioloid King Spider of thesis sections 2.4.3 and 4.5.3 in ODE: a body and six legs
// of three AX-12 servos each, with a wall ahead and an IR distance sensor facing it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "sims/humanoid/humanoid_model.h"

struct dxWorld;
struct dxBody;
struct dxGeom;
struct dxJoint;
struct dxJointGroup;
struct dxThreadingImplementation;
struct dContact;
struct dJointFeedback;

namespace skygraph::bioloid {

using humanoid::JointRange;
using humanoid::LinkMass;
using humanoid::Shape;

inline constexpr int kJointCount = 18;              // q1 .. q18
inline constexpr int kLinkCount = 1 + kJointCount;  // the body, then the child of each joint
inline constexpr int kBodyLink = 0;
// The IR sensor sits on the front face of the body, this far ahead of its centre.
inline constexpr double kSensorForward = 0.08;

// ROBOTIS's published AX-12A figures (at 12 V): 1.5 Nm stall torque, 59 rpm without load.
inline constexpr double kAx12StallTorque = 1.5;
inline constexpr double kAx12NoLoadSpeed = 59.0 * 2.0 * 3.14159265358979323846 / 60.0;

struct SpiderOptions {
  // The exact (Dantzig LCP) stepper is what SkyAI used for its simulations; quickstep is faster.
  bool quick_step = false;
  int quick_step_iterations = 20;
  double time_step = 0.002;
  // The AX-12's position loop as a velocity servo: speed = servo_gain (target - q), clipped at
  // max_speed, with at most torque_limit (ODE's joint motor, implicit, so stiff yet stable).
  double servo_gain = 20.0;
  double max_speed = kAx12NoLoadSpeed;
  double torque_limit = kAx12StallTorque;
  double friction = 0.8;
  // The wall's plane x = wall_x (normal -x), and the IR sensor's clip range.
  double wall_x = 1.0;
  double ir_min = 0.02;
  double ir_max = 1.5;
};

// The King Spider with the thesis's (SkyAI's) joint numbering: q1, q2 the front hips (yaw),
// q3, q4 the front thighs, q5, q6 the front shanks; q7 .. q12 the middle legs and q13 .. q18 the
// rear legs in the same order; odd joints on the left. Angles in radians; joint j of the array is
// q_{j+1}.
class SpiderModel {
 public:
  explicit SpiderModel(const SpiderOptions& options = {});
  ~SpiderModel();
  SpiderModel(const SpiderModel&) = delete;
  SpiderModel& operator=(const SpiderModel&) = delete;

  // Every joint at `q` (18 values, clamped to the limits; also the servo targets, so the pose
  // holds), the body level with its centre at (x, y) and its feet `clearance` above the ground.
  void reset(const Eigen::VectorXd& q, double x = 0.0, double y = 0.0, double clearance = 0.001);
  // Rigid placement of the posed robot: `placement` maps the model frame (body centre at the
  // origin, feet at z = -foot depth) to the world. For tests of the sensor's geometry.
  void reset(const Eigen::VectorXd& q, const Eigen::Isometry3d& placement);

  // Servo goals, clamped to the joint limits as SkyAI's constrain_angles does.
  void setTargets(const Eigen::VectorXd& q_target);
  // What the servo bus sets per servo (drivers/busim/spider_backend.h): torque off leaves the
  // joint limp (its stops still hold); a moving speed below max_speed slows the servo.
  void setTorque(int j, bool on);
  void setServoSpeed(int j, double rad_per_s);
  // The torque the joint's motor and stops exerted in the last physics step (Nm, about the
  // hinge axis), as the servo's load sees it.
  double jointTorque(int j) const;
  // Advances by round(dt_total / time_step) physics steps; does nothing once unstable.
  void step(double dt_total);

  Eigen::VectorXd jointAngles() const;
  Eigen::VectorXd jointVelocities() const;
  const Eigen::VectorXd& targets() const { return targets_; }
  Eigen::Vector3d bodyPosition() const;
  Eigen::Matrix3d bodyRotation() const;
  // The IR sensor on the front face of the body, looking along the body's x axis: the distance
  // to the wall's plane along that axis, clipped to [ir_min, ir_max] (ir_max when it looks away).
  double irDistance() const;
  Eigen::Vector3d irPosition() const;
  Eigen::Vector3d irAxis() const;
  // Whether any part touched the wall during the last call to step().
  bool wallContact() const { return wall_contact_; }
  bool unstable() const;

  double totalMass() const;
  LinkMass linkMass(int link) const;
  static JointRange jointRange(int j);
  // Lowest point below the body centre of the robot posed at q (its feet, at rest).
  static double standingHeight(const Eigen::VectorXd& q);
  double time() const { return time_; }
  const SpiderOptions& options() const { return options_; }
  std::vector<Shape> shapes() const;
  // The wall as a box (a slab behind the plane), for drawing.
  Shape wallShape() const;

 private:
  void build();
  void collide(dxGeom* a, dxGeom* b, bool wall);
  bool physicsDiverged() const;
  double hingeAngle(int j) const;

  SpiderOptions options_;
  dxWorld* world_ = nullptr;
  dxThreadingImplementation* threading_ = nullptr;
  dxGeom* ground_ = nullptr;
  dxGeom* wall_ = nullptr;
  dxJointGroup* contacts_ = nullptr;
  std::array<dxBody*, kLinkCount> bodies_{};
  std::array<dxGeom*, kLinkCount> geoms_{};
  std::array<dxJoint*, kJointCount> joints_{};
  std::vector<dContact> contact_buffer_;
  std::vector<dJointFeedback> feedback_;
  std::array<double, kJointCount> servo_speed_{};
  std::array<bool, kJointCount> torque_on_{};
  Eigen::VectorXd targets_ = Eigen::VectorXd::Zero(kJointCount);
  bool wall_contact_ = false;
  bool diverged_ = false;
  double time_ = 0;
};

}  // namespace skygraph::bioloid
