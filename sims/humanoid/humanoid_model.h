#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <vector>

// Forward declarations of ODE's opaque handles keep <ode/ode.h> out of every includer.
struct dxWorld;
struct dxBody;
struct dxGeom;
struct dxJoint;
struct dxJointGroup;
struct dxThreadingImplementation;
struct dContact;

namespace skygraph::humanoid {

inline constexpr int kLinkCount = 18;
inline constexpr int kJointCount = 17;
inline constexpr int kStateDim = 47;

// One collision/visual primitive in world coordinates, enough to draw the robot without ODE.
struct Shape {
  enum class Kind { box, capsule, sphere };
  Kind kind = Kind::box;
  int link = 0;
  // box: edge lengths x, y, z; capsule: radius, cylinder length (axis = local z); sphere: radius.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// A link's mass and its inertia about its centre, in the link's own axes (ODE's dMass).
struct LinkMass {
  double mass = 0;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

struct JointRange {
  double lo = 0;
  double hi = 0;
};

struct HumanoidOptions {
  // The exact (Dantzig LCP) stepper is what SkyAI used; quickstep trades accuracy for speed.
  bool quick_step = false;
  int quick_step_iterations = 20;
  double time_step = 0.0002;
  double kp = 2.5;
  double kd = 0.08;
  double torque_limit = 10.5 * 9.8 / 100.0;
  // The real actuators cannot exceed the limit, so direct torques are clipped unless a test
  // deliberately wants to break the simulation.
  bool clip_direct_torques = true;
  // SkyAI's fall detection: each link's ground contact (1 or 0 per physics step) through a
  // second-order low-pass filter, a contact where the output passes the threshold; a touch of a
  // few milliseconds is then no fall. Off: any contact during a step counts.
  bool filter_contacts = false;
  double contact_cutoff_hz = 10;
  double contact_q = 0.8;
  double contact_threshold = 0.1;
};

// A second-order low-pass filter (the biquad of the audio-EQ cookbook, bilinear transform) for
// one signal sampled every `dt`.
class LowPass2 {
 public:
  LowPass2(double cutoff_hz, double q, double dt);
  double step(double x);
  // Starts at rest at `steady` (its gain at zero frequency is 1), so that a signal that does not
  // start from zero passes without a transient.
  void reset(double steady = 0) { x1_ = x2_ = y1_ = y2_ = steady; }

 private:
  double b0_, b1_, b2_, a1_, a2_;
  double x1_ = 0, x2_ = 0, y1_ = 0, y2_ = 0;
};

// The 18-link, 17-hinge small humanoid of the thesis (SkyAI humanoid01) in ODE, with the PD
// servo of every joint evaluated at each 0.2 ms physics step.
class HumanoidModel {
 public:
  explicit HumanoidModel(const HumanoidOptions& options = {});
  ~HumanoidModel();
  HumanoidModel(const HumanoidModel&) = delete;
  HumanoidModel& operator=(const HumanoidModel&) = delete;

  // Standing pose, all joints at zero, feet flat on the ground, zero velocities, PD mode with
  // zero targets.
  void reset();
  // The standing pose moved rigidly: `placement` maps the standing frame (origin on the ground
  // between the feet) to the world; the caller keeps the robot clear of the ground.
  void reset(const Eigen::Isometry3d& placement);
  // A posed start: every joint at `joint_angles` (17 values; the PD targets too, so the pose
  // holds), the whole moved by `placement` as above.
  void reset(const Eigen::Isometry3d& placement, const Eigen::VectorXd& joint_angles);

  // PD mode: each joint servoes to its target (radians).
  void setTargets(const Eigen::VectorXd& q_target);
  // Direct mode: the given torques (Nm) are applied until setTargets is called again.
  void setTorques(const Eigen::VectorXd& torques);

  // Advances by round(dt_total / time_step) physics steps; does nothing once unstable.
  void step(double dt_total);
  // Wall seconds spent in step() by every model of this process so far, so that a benchmark can
  // tell the engine's own cost from the physics' (bench_humanoid). Two clock reads per call.
  static double steppingSeconds();

  // Root position (centre of the body link), quaternion (w, x, y, z), linear velocity, angular
  // velocity, 17 joint angles, 17 joint velocities.
  Eigen::VectorXd state() const;
  Eigen::VectorXd jointAngles() const;
  Eigen::VectorXd jointVelocities() const;
  double bodyHeight() const;
  // Whether the body box / head touched the ground during the last call to step() (filtered as
  // HumanoidOptions::filter_contacts says).
  bool bodyContact() const { return body_contact_; }
  bool headContact() const { return head_contact_; }
  bool unstable() const;

  double totalMass() const;
  LinkMass linkMass(int link) const;
  static JointRange jointRange(int i);
  double time() const { return time_; }
  const HumanoidOptions& options() const { return options_; }
  std::vector<Shape> shapes() const;

 private:
  // A pair of geoms that may touch: link against link (never two links joined by a hinge,
  // whose shapes overlap at the joint by design), or the ground (a < 0) against a link.
  struct CollisionPair {
    int a;
    int b;
  };
  void collideAll();
  void collide(dxGeom* a, dxGeom* b);
  void build();
  void applyJointTorques();
  bool physicsDiverged() const;

  HumanoidOptions options_;
  dxWorld* world_ = nullptr;
  dxThreadingImplementation* threading_ = nullptr;
  dxGeom* ground_ = nullptr;
  dxJointGroup* contacts_ = nullptr;
  std::array<dxBody*, kLinkCount> bodies_{};
  std::array<dxGeom*, kLinkCount> geoms_{};
  std::array<dxJoint*, kJointCount> joints_{};
  // ODE's hinge angle is the joint angle minus this, so that the stops sit symmetric about
  // ODE's zero, far from its wrap at +-pi (see the constructor).
  std::array<double, kJointCount> zero_offset_{};
  double hingeAngle(int j) const;
  std::array<Eigen::Vector3d, kLinkCount> standing_position_{};
  std::vector<CollisionPair> pairs_;
  // Scratch for dCollide, reused every step (a dContact is ~200 bytes).
  std::vector<dContact> contact_buffer_;

  Eigen::VectorXd targets_ = Eigen::VectorXd::Zero(kJointCount);
  Eigen::VectorXd torques_ = Eigen::VectorXd::Zero(kJointCount);
  bool torque_mode_ = false;
  bool body_contact_ = false;
  bool head_contact_ = false;
  bool body_touch_ = false;  // raw contacts of the current physics step
  bool head_touch_ = false;
  LowPass2 body_filter_, head_filter_;
  bool diverged_ = false;
  double time_ = 0;
};

}  // namespace skygraph::humanoid
