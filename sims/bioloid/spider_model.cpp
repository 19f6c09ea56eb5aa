#include "sims/bioloid/spider_model.h"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include "sims/ode/ode_world.h"

namespace skygraph::bioloid {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kGravity = 9.8;
constexpr double kWorldCfm = 1e-5;
constexpr double kSoftCfm = 0.001;
constexpr int kMaxContacts = 8;
constexpr double kMaxLinearSpeed = 50.0;
constexpr double kMaxAngularSpeed = 500.0;
constexpr double kMaxStopOvershoot = 0.35;

// Dimensions (metres) and masses (kg), approximations from ROBOTIS's published figures: an AX-12
// is 32 x 50 x 40 mm and 55 g. The body holds the CM-5 controller with its battery pack (about
// 250 g), the six hip servos (330 g) and the two frame plates (100 g). A thigh is the bracket
// carrying the next servo: that servo and its frame, 65 g; a shank is frame and foot only.
constexpr double bx = 2 * kSensorForward, by = 0.11, bz = 0.045, body_mass = 0.68;
constexpr double mount_x[3] = {0.06, 0.0, -0.06};  // front, middle, rear hips
constexpr double coxa_l = 0.05, femur_l = 0.07, link_w = 0.032, link_h = 0.04, link_mass = 0.065;
constexpr double tibia_l = 0.10, tibia_r = 0.012, tibia_mass = 0.025;  // tip to tip
constexpr double wall_thickness = 0.05;

// SkyAI's angle limits for q1 .. q18 in degrees (humanoid01.md, "Bioloid King Spider").
constexpr double kMaxDeg[kJointCount] = {-20, 45, 90, 90, 90, 80, 45, 45, 90,
                                         90,  90, 80, 45, 0,  90, 90, 90, 80};
constexpr double kMinDeg[kJointCount] = {-45, 20,  -90, -90, -80, -90, -45, -45, -90,
                                         -90, -80, -90, 0,   -45, -90, -90, -80, -90};

// Joint j = 6 p + 2 k + s: leg pair p (front, middle, rear), part k (0 hip yaw, 1 thigh, 2
// shank), side s (0 left, 1 right). The hips turn about z, the thigh and shank about the leg's
// horizontal cross axis (x at zero yaw), one axis for both sides, so that mirrored joints have
// opposite signs (SkyAI's coupling q1 = -q2, q3 = -q4, ...).
int jointOf(int pair, int part, int side) {
  return 6 * pair + 2 * part + side;
}
int linkOfJoint(int j) {
  return j + 1;
}

struct LinkSpec {
  Shape::Kind kind;
  Eigen::Vector3d size;  // box: edges; capsule: radius, cylinder length (local z)
  double mass;
  Eigen::Vector3d centre;  // in the model frame at the zero pose (body centre at the origin)
};

struct JointSpec {
  int parent;
  int child;
  Eigen::Vector3d axis;
  Eigen::Vector3d anchor;
};

std::array<LinkSpec, kLinkCount> linkSpecs() {
  using V = Eigen::Vector3d;
  std::array<LinkSpec, kLinkCount> s{};
  s[kBodyLink] = {Shape::Kind::box, V(bx, by, bz), body_mass, V::Zero()};
  for (int p = 0; p < 3; ++p)
    for (int side = 0; side < 2; ++side) {
      const double out = side == 0 ? 1.0 : -1.0;
      const double y0 = out * 0.5 * by;
      s[linkOfJoint(jointOf(p, 0, side))] = {Shape::Kind::box, V(link_w, coxa_l, link_h), link_mass,
                                             V(mount_x[p], y0 + out * 0.5 * coxa_l, 0)};
      s[linkOfJoint(jointOf(p, 1, side))] = {Shape::Kind::box, V(link_w, femur_l, link_h),
                                             link_mass,
                                             V(mount_x[p], y0 + out * (coxa_l + 0.5 * femur_l), 0)};
      s[linkOfJoint(jointOf(p, 2, side))] = {
          Shape::Kind::capsule, V(tibia_r, tibia_l - 2 * tibia_r, 0), tibia_mass,
          V(mount_x[p], y0 + out * (coxa_l + femur_l), -0.5 * tibia_l)};
    }
  return s;
}

std::array<JointSpec, kJointCount> jointSpecs() {
  using V = Eigen::Vector3d;
  std::array<JointSpec, kJointCount> s{};
  for (int p = 0; p < 3; ++p)
    for (int side = 0; side < 2; ++side) {
      const double out = side == 0 ? 1.0 : -1.0;
      const double y0 = out * 0.5 * by;
      const int hip = jointOf(p, 0, side), thigh = jointOf(p, 1, side), shank = jointOf(p, 2, side);
      s[hip] = {kBodyLink, linkOfJoint(hip), V::UnitZ(), V(mount_x[p], y0, 0)};
      s[thigh] = {linkOfJoint(hip), linkOfJoint(thigh), V::UnitX(),
                  V(mount_x[p], y0 + out * coxa_l, 0)};
      s[shank] = {linkOfJoint(thigh), linkOfJoint(shank), V::UnitX(),
                  V(mount_x[p], y0 + out * (coxa_l + femur_l), 0)};
    }
  return s;
}

// Each link's pose in the model frame with the joints at q: a child is its parent's pose times
// the turn about its hinge line (parents come first in the joint order of each leg).
std::array<Eigen::Isometry3d, kLinkCount> forwardKinematics(const Eigen::VectorXd& q) {
  std::array<Eigen::Isometry3d, kLinkCount> pose;
  pose.fill(Eigen::Isometry3d::Identity());
  const auto joints = jointSpecs();
  for (int p = 0; p < 3; ++p)
    for (int side = 0; side < 2; ++side)
      for (int part = 0; part < 3; ++part) {
        const int j = jointOf(p, part, side);
        const JointSpec& js = joints[j];
        Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
        turn.translate(js.anchor);
        turn.rotate(Eigen::AngleAxisd(q[j], js.axis));
        turn.translate(-js.anchor);
        pose[js.child] = pose[js.parent] * turn;
      }
  return pose;
}

double lowestPointOf(const Shape& s) {
  if (s.kind == Shape::Kind::capsule)
    return s.position.z() - s.size[0] - 0.5 * s.size[1] * std::abs(s.rotation(2, 2));
  return s.position.z() - 0.5 * s.rotation.row(2).cwiseAbs().dot(s.size);
}

std::vector<Shape> posedShapes(const Eigen::VectorXd& q, const Eigen::Isometry3d& placement) {
  const auto links = linkSpecs();
  const auto pose = forwardKinematics(q);
  std::vector<Shape> out;
  for (int i = 0; i < kLinkCount; ++i) {
    const Eigen::Isometry3d world = placement * pose[i];
    Shape s;
    s.kind = links[i].kind;
    s.link = i;
    s.size = links[i].size;
    s.rotation = world.linear();
    s.position = world * links[i].centre;
    out.push_back(s);
  }
  return out;
}

Eigen::VectorXd clampToLimits(const Eigen::VectorXd& q) {
  Eigen::VectorXd c(kJointCount);
  for (int j = 0; j < kJointCount; ++j) {
    const JointRange r = SpiderModel::jointRange(j);
    // A NaN goal holds the joint where the lower limit is rather than reaching ODE.
    c[j] = std::isfinite(q[j]) ? std::clamp(q[j], r.lo, r.hi) : r.lo;
  }
  return c;
}

}  // namespace

SpiderModel::SpiderModel(const SpiderOptions& options) : options_(options) {
  if (!(options_.time_step > 0)) throw std::invalid_argument("SpiderModel: time_step must be > 0");
  if (!(options_.servo_gain > 0) || !(options_.max_speed > 0) || !(options_.torque_limit > 0))
    throw std::invalid_argument("SpiderModel: servo_gain, max_speed and torque_limit must be > 0");
  if (!(options_.ir_min >= 0) || !(options_.ir_max > options_.ir_min))
    throw std::invalid_argument("SpiderModel: the IR range needs 0 <= ir_min < ir_max");
  ode::initThread();
  build();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kJointCount);
  reset(q);
}

SpiderModel::~SpiderModel() {
  dJointGroupDestroy(contacts_);
  for (dGeomID g : geoms_) dGeomDestroy(g);
  dGeomDestroy(ground_);
  dGeomDestroy(wall_);
  ode::World w{world_, threading_};
  ode::destroyWorld(w);
}

void SpiderModel::build() {
  const ode::World w = ode::createWorld(kGravity, kWorldCfm, options_.quick_step_iterations);
  world_ = w.world;
  threading_ = w.threading;
  contacts_ = dJointGroupCreate(0);
  ground_ = dCreatePlane(nullptr, 0, 0, 1, 0);
  // ODE's plane n.p = d is solid where n.p < d: with n = -x, everything beyond x = wall_x.
  wall_ = dCreatePlane(nullptr, -1, 0, 0, -options_.wall_x);
  contact_buffer_.resize(kMaxContacts);
  feedback_.resize(kJointCount);  // before the joints point at it

  // The bodies are made at the zero pose, standing, where the hinges are defined; reset() poses.
  const auto links = linkSpecs();
  for (int i = 0; i < kLinkCount; ++i) {
    const LinkSpec& l = links[i];
    dBodyID b = dBodyCreate(world_);
    dMass m;
    dGeomID g = nullptr;
    if (l.kind == Shape::Kind::box) {
      dMassSetBoxTotal(&m, l.mass, l.size.x(), l.size.y(), l.size.z());
      g = dCreateBox(nullptr, l.size.x(), l.size.y(), l.size.z());
    } else {
      dMassSetCapsuleTotal(&m, l.mass, 3, l.size.x(), l.size.y());
      g = dCreateCapsule(nullptr, l.size.x(), l.size.y());
    }
    dBodySetMass(b, &m);
    dGeomSetBody(g, b);
    const Eigen::Vector3d c = l.centre + Eigen::Vector3d(0, 0, tibia_l);
    dBodySetPosition(b, c.x(), c.y(), c.z());
    bodies_[i] = b;
    geoms_[i] = g;
  }
  const auto joints = jointSpecs();
  for (int j = 0; j < kJointCount; ++j) {
    const JointSpec& s = joints[j];
    dJointID h = dJointCreateHinge(world_, nullptr);
    // Child first: ODE's angle then grows as the child turns positively about the axis.
    dJointAttach(h, bodies_[s.child], bodies_[s.parent]);
    const Eigen::Vector3d a = s.anchor + Eigen::Vector3d(0, 0, tibia_l);
    dJointSetHingeAnchor(h, a.x(), a.y(), a.z());
    dJointSetHingeAxis(h, s.axis.x(), s.axis.y(), s.axis.z());
    const JointRange r = jointRange(j);
    // The servo's angle limits as stops, hi first so ODE accepts a lo above its default hi.
    dJointSetHingeParam(h, dParamHiStop, r.hi);
    dJointSetHingeParam(h, dParamLoStop, r.lo);
    dJointSetHingeParam(h, dParamFMax, options_.torque_limit);
    dJointSetFeedback(h, &feedback_[static_cast<std::size_t>(j)]);
    joints_[j] = h;
    servo_speed_[static_cast<std::size_t>(j)] = options_.max_speed;
    torque_on_[static_cast<std::size_t>(j)] = true;
  }
}

void SpiderModel::reset(const Eigen::VectorXd& q, double x, double y, double clearance) {
  if (q.size() != kJointCount)
    throw std::invalid_argument("SpiderModel::reset: expected 18 joint angles, got " +
                                std::to_string(q.size()));
  const Eigen::VectorXd qc = clampToLimits(q);
  reset(qc, Eigen::Isometry3d(Eigen::Translation3d(x, y, clearance + standingHeight(qc))));
}

void SpiderModel::reset(const Eigen::VectorXd& q, const Eigen::Isometry3d& placement) {
  if (q.size() != kJointCount)
    throw std::invalid_argument("SpiderModel::reset: expected 18 joint angles, got " +
                                std::to_string(q.size()));
  const Eigen::VectorXd qc = clampToLimits(q);
  const auto links = linkSpecs();
  const auto pose = forwardKinematics(qc);
  // Seeded here so that the quick stepper's constraint order, and with it an episode, depends on
  // the commands alone (as the humanoid).
  dRandSetSeed(1);
  for (int i = 0; i < kLinkCount; ++i) {
    const Eigen::Isometry3d world = placement * pose[i];
    const Eigen::Vector3d p = world * links[i].centre;
    dMatrix3 r;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) r[a * 4 + b] = world.linear()(a, b);
      r[a * 4 + 3] = 0;
    }
    dBodySetPosition(bodies_[i], p.x(), p.y(), p.z());
    dBodySetRotation(bodies_[i], r);
    dBodySetLinearVel(bodies_[i], 0, 0, 0);
    dBodySetAngularVel(bodies_[i], 0, 0, 0);
    dBodySetForce(bodies_[i], 0, 0, 0);
    dBodySetTorque(bodies_[i], 0, 0, 0);
    dBodyEnable(bodies_[i]);
  }
  dJointGroupEmpty(contacts_);
  targets_ = qc;
  wall_contact_ = false;
  diverged_ = false;
  time_ = 0;
}

void SpiderModel::setTargets(const Eigen::VectorXd& q_target) {
  if (q_target.size() != kJointCount)
    throw std::invalid_argument("SpiderModel::setTargets: expected 18 values, got " +
                                std::to_string(q_target.size()));
  targets_ = clampToLimits(q_target);
}

void SpiderModel::collide(dGeomID a, dGeomID b, bool wall) {
  dContact* c = contact_buffer_.data();
  const int n = dCollide(a, b, kMaxContacts, &c[0].geom, sizeof(dContact));
  if (n <= 0) return;
  if (wall) wall_contact_ = true;
  dBodyID bb = dGeomGetBody(b);
  for (int i = 0; i < n; ++i) {
    c[i].surface = {};
    c[i].surface.mode = dContactApprox1 | dContactSoftCFM;
    c[i].surface.mu = options_.friction;
    c[i].surface.soft_cfm = kSoftCfm;
    dJointID cj = dJointCreateContact(world_, contacts_, &c[i]);
    dJointAttach(cj, nullptr, bb);
  }
}

void SpiderModel::step(double dt_total) {
  wall_contact_ = false;
  if (diverged_ || !(dt_total > 0)) return;
  const long n = std::max(1L, std::lround(dt_total / options_.time_step));
  for (long k = 0; k < n; ++k) {
    for (int j = 0; j < kJointCount; ++j) {
      const double v = options_.servo_gain * (targets_[j] - hingeAngle(j));
      const double top = servo_speed_[static_cast<std::size_t>(j)];
      dJointSetHingeParam(joints_[j], dParamVel, std::clamp(v, -top, top));
    }
    // Only the ground and the wall: the legs do not collide with each other or with the body (a
    // leg's swing keeps it clear of the body; adjacent legs could meet at the ends of their
    // ranges, which this model lets pass).
    for (int i = 0; i < kLinkCount; ++i) {
      dReal box[6];
      dGeomGetAABB(geoms_[i], box);
      if (box[4] <= 1e-9) collide(ground_, geoms_[i], false);
      if (box[1] >= options_.wall_x - 1e-9) collide(wall_, geoms_[i], true);
    }
    if (options_.quick_step)
      dWorldQuickStep(world_, options_.time_step);
    else
      dWorldStep(world_, options_.time_step);
    dJointGroupEmpty(contacts_);
    time_ += options_.time_step;
    if (physicsDiverged()) {
      diverged_ = true;
      return;
    }
  }
}

bool SpiderModel::physicsDiverged() const {
  for (dBodyID b : bodies_) {
    const dReal* p = dBodyGetPosition(b);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(p[k]) || !std::isfinite(v[k]) || !std::isfinite(w[k])) return true;
    if (Eigen::Vector3d(v[0], v[1], v[2]).norm() > kMaxLinearSpeed) return true;
    if (Eigen::Vector3d(w[0], w[1], w[2]).norm() > kMaxAngularSpeed) return true;
  }
  return false;
}

bool SpiderModel::unstable() const {
  if (diverged_ || physicsDiverged()) return true;
  const Eigen::VectorXd q = jointAngles();
  if (!q.allFinite()) return true;
  for (int j = 0; j < kJointCount; ++j) {
    const JointRange r = jointRange(j);
    if (q[j] < r.lo - kMaxStopOvershoot || q[j] > r.hi + kMaxStopOvershoot) return true;
  }
  return false;
}

void SpiderModel::setTorque(int j, bool on) {
  torque_on_.at(static_cast<std::size_t>(j)) = on;
  dJointSetHingeParam(joints_[j], dParamFMax, on ? options_.torque_limit : 0.0);
}

void SpiderModel::setServoSpeed(int j, double rad_per_s) {
  servo_speed_.at(static_cast<std::size_t>(j)) = std::clamp(rad_per_s, 0.0, options_.max_speed);
}

double SpiderModel::jointTorque(int j) const {
  const dJointFeedback& f = feedback_.at(static_cast<std::size_t>(j));
  dVector3 axis;
  dJointGetHingeAxis(joints_[j], axis);
  return f.t1[0] * axis[0] + f.t1[1] * axis[1] + f.t1[2] * axis[2];
}

double SpiderModel::hingeAngle(int j) const {
  return dJointGetHingeAngle(joints_[j]);
}

Eigen::VectorXd SpiderModel::jointAngles() const {
  Eigen::VectorXd q(kJointCount);
  for (int j = 0; j < kJointCount; ++j) q[j] = hingeAngle(j);
  return q;
}

Eigen::VectorXd SpiderModel::jointVelocities() const {
  Eigen::VectorXd dq(kJointCount);
  for (int j = 0; j < kJointCount; ++j) dq[j] = dJointGetHingeAngleRate(joints_[j]);
  return dq;
}

Eigen::Vector3d SpiderModel::bodyPosition() const {
  const dReal* p = dBodyGetPosition(bodies_[kBodyLink]);
  return {p[0], p[1], p[2]};
}

Eigen::Matrix3d SpiderModel::bodyRotation() const {
  const dReal* r = dBodyGetRotation(bodies_[kBodyLink]);
  Eigen::Matrix3d m;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) m(a, b) = r[a * 4 + b];
  return m;
}

Eigen::Vector3d SpiderModel::irPosition() const {
  return bodyPosition() + bodyRotation() * Eigen::Vector3d(kSensorForward, 0, 0);
}

Eigen::Vector3d SpiderModel::irAxis() const {
  return bodyRotation().col(0);
}

double SpiderModel::irDistance() const {
  const Eigen::Vector3d p = irPosition(), a = irAxis();
  // Along the axis to the plane x = wall_x; looking away (or along the wall) reads the maximum.
  if (a.x() <= 1e-9) return options_.ir_max;
  return std::clamp((options_.wall_x - p.x()) / a.x(), options_.ir_min, options_.ir_max);
}

LinkMass SpiderModel::linkMass(int link) const {
  if (link < 0 || link >= kLinkCount) throw std::out_of_range("SpiderModel::linkMass");
  dMass m;
  dBodyGetMass(bodies_[link], &m);
  LinkMass out;
  out.mass = m.mass;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.inertia(i, j) = m.I[i * 4 + j];
  return out;
}

double SpiderModel::totalMass() const {
  double total = 0;
  for (int i = 0; i < kLinkCount; ++i) total += linkMass(i).mass;
  return total;
}

JointRange SpiderModel::jointRange(int j) {
  if (j < 0 || j >= kJointCount) throw std::out_of_range("SpiderModel::jointRange");
  return {kMinDeg[j] * kDeg, kMaxDeg[j] * kDeg};
}

double SpiderModel::standingHeight(const Eigen::VectorXd& q) {
  double low = std::numeric_limits<double>::infinity();
  for (const Shape& s : posedShapes(clampToLimits(q), Eigen::Isometry3d::Identity()))
    low = std::min(low, lowestPointOf(s));
  return -low;
}

std::vector<Shape> SpiderModel::shapes() const {
  const auto links = linkSpecs();
  std::vector<Shape> out;
  out.reserve(kLinkCount);
  for (int i = 0; i < kLinkCount; ++i) {
    Shape s;
    s.kind = links[i].kind;
    s.link = i;
    s.size = links[i].size;
    const dReal* r = dGeomGetRotation(geoms_[i]);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s.rotation(a, b) = r[a * 4 + b];
    const dReal* p = dGeomGetPosition(geoms_[i]);
    s.position = Eigen::Vector3d(p[0], p[1], p[2]);
    out.push_back(s);
  }
  return out;
}

Shape SpiderModel::wallShape() const {
  Shape s;
  s.kind = Shape::Kind::box;
  s.link = -1;
  s.size = Eigen::Vector3d(wall_thickness, 1.2, 0.3);
  s.position = Eigen::Vector3d(options_.wall_x + 0.5 * wall_thickness, 0, 0.15);
  return s;
}

}  // namespace skygraph::bioloid
