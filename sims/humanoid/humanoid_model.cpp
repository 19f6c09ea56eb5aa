#include "sims/humanoid/humanoid_model.h"

#include <ode/ode.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include "sims/ode/ode_world.h"

namespace skygraph::humanoid {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.8;
constexpr double kWorldCfm = 1e-5;
constexpr double kStopFudge = 0.8;
constexpr int kMaxContacts = 10;
constexpr double kBounce = 1e-5;
constexpr double kSoftCfm = 0.001;
constexpr double kMassScale = 1.2 / 0.7397;
constexpr int kBodyLink = 0;
constexpr int kHeadLink = 1;

// Beyond these the integration has blown up. The bounds are loose because the model has no
// actuator speed limit: a 1 Nm torque spins the 52 g head to ~600 rad/s before its stop.
constexpr double kMaxLinearSpeed = 100.0;
constexpr double kMaxAngularSpeed = 5000.0;
constexpr double kMaxJointSpeed = 5000.0;
constexpr double kMaxStopOvershoot = 0.35;

// Offsets of the SkyAI humanoid01 model (metres).
constexpr double dha = 0.0155, dhb = 0.01177, dhc = 0.031, dhd = 0.03144, dhe = 0.01761;
constexpr double dwya = 0.023, dwyb = 0.0282, dwyc = 0.023, dwyd = 0.0025;
constexpr double dwxa = 0.0084, dwxb = 0.0105;

constexpr double kRootHeight = 0.242095;

enum class Axis { x, y, z };

struct LinkSpec {
  Shape::Kind kind;
  Eigen::Vector3d size;  // as in Shape::size
  Axis capsule_axis;     // only for capsules
  double raw_mass;
  Eigen::Vector3d offset;  // centre relative to the root, standing
};

struct JointSpec {
  int parent;
  int child;
  Axis axis;
  Eigen::Vector3d anchor;  // relative to the root, standing
  double lo_pi;
  double hi_pi;
};

// Body box, capsules and feet as listed in humanoid01.md. A capsule's listed length is tip to
// tip, as in SkyAI's model: ODE gets a cylinder part of length - 2 r, for the geometry and the
// mass alike. The joints are placed with the listed lengths.
constexpr double bx = 0.037, by = 0.10537, bz = 0.09315;
constexpr double hx = 0.041, hy = 0.021, hz = 0.0394;
constexpr double arm_r = 0.012, shoulder_l = 0.02961, upper_l = 0.0595, fore_l = 0.07227;
constexpr double ball_r = 0.027, leg_r = 0.018575, thigh_l = 0.05799, shank_l = 0.05748;
constexpr double fx = 0.1, fy = 0.061, fz = 0.02852;
constexpr double shoulder_z = 0.5 * bz - dha;
constexpr double hip_z = -0.5 * bz - dhc;
constexpr double ankle_pitch_z = hip_z - thigh_l - shank_l;
constexpr double arm_y = 0.5 * by + shoulder_l;

std::array<LinkSpec, kLinkCount> linkSpecs() {
  using K = Shape::Kind;
  using V = Eigen::Vector3d;
  auto box = [](double m, V s, V o) { return LinkSpec{K::box, s, Axis::z, m, o}; };
  auto capsule = [](double m, double r, double l, Axis a, V o) {
    return LinkSpec{K::capsule, V(r, l - 2 * r, 0), a, m, o};
  };
  auto sphere = [](double m, double r, V o) { return LinkSpec{K::sphere, V(r, 0, 0), Axis::z, m, o}; };
  std::array<LinkSpec, kLinkCount> s{};
  s[0] = box(0.2196, V(bx, by, bz), V(0, 0, 0));
  s[1] = box(0.0323, V(hx, hy, hz), V(dwxa - dwxb + 0.5 * hx, 0, 0.5 * bz + 0.5 * hz));
  for (int side = 0; side < 2; ++side) {
    const double sy = side == 0 ? 1.0 : -1.0;
    const int a = side == 0 ? 2 : 5;
    s[a] = capsule(0.00544, arm_r, shoulder_l, Axis::y,
                   V(0, sy * (0.5 * by + 0.5 * shoulder_l), shoulder_z));
    s[a + 1] = capsule(0.04016, arm_r, upper_l, Axis::z, V(0, sy * arm_y, shoulder_z - 0.5 * upper_l));
    s[a + 2] = capsule(0.0374, arm_r, fore_l, Axis::z,
                       V(0, sy * arm_y, shoulder_z - upper_l - 0.5 * fore_l));
    const int l = side == 0 ? 8 : 13;
    s[l] = sphere(0.00895, ball_r, V(0, sy * dwyb, -0.5 * bz + 0.5 * dhb - 0.5 * dhc));
    s[l + 1] = capsule(0.06784, leg_r, thigh_l, Axis::z, V(0, sy * dwyb, hip_z - 0.5 * thigh_l));
    s[l + 2] = capsule(0.04016, leg_r, shank_l, Axis::z,
                       V(0, sy * dwyb, hip_z - thigh_l - 0.5 * shank_l));
    s[l + 3] = sphere(0.00895, ball_r, V(0, sy * dwyb, ankle_pitch_z - 0.5 * dhd));
    s[l + 4] = box(0.035, V(fx, fy, fz),
                   V(0, sy * (dwyd + 0.5 * fy), ankle_pitch_z - dhd - dhe + 0.5 * fz));
  }
  return s;
}

std::array<JointSpec, kJointCount> jointSpecs() {
  using V = Eigen::Vector3d;
  constexpr double t12 = 1.0 / 12.0, n9 = 1.0 / 9.0, e18 = 1.0 / 18.0;
  return {{
      {0, 1, Axis::z, V(dwxa, 0, 0.5 * bz), -0.5, 0.5},
      {0, 2, Axis::y, V(0, 0.5 * by, shoulder_z), -0.5, 0.99},
      {2, 3, Axis::x, V(0, arm_y, shoulder_z), -0.99, t12},
      {3, 4, Axis::y, V(0, arm_y, shoulder_z - upper_l), -0.5, 0.5},
      {0, 5, Axis::y, V(0, -0.5 * by, shoulder_z), -0.5, 0.99},
      {5, 6, Axis::x, V(0, -arm_y, shoulder_z), -t12, 0.99},
      {6, 7, Axis::y, V(0, -arm_y, shoulder_z - upper_l), -0.5, 0.5},
      {0, 8, Axis::x, V(0, dwya, -0.5 * bz + dhb), -0.5, n9},
      {8, 9, Axis::y, V(0, dwyb, hip_z), -0.5, 0.5},
      {9, 10, Axis::y, V(0, dwyb, hip_z - thigh_l), -0.78, e18},
      {10, 11, Axis::y, V(0, dwyb, ankle_pitch_z), -1, 1},
      {11, 12, Axis::x, V(0, dwyc, ankle_pitch_z - dhd), -1, 1},
      {0, 13, Axis::x, V(0, -dwya, -0.5 * bz + dhb), -n9, 0.5},
      {13, 14, Axis::y, V(0, -dwyb, hip_z), -0.5, 0.5},
      {14, 15, Axis::y, V(0, -dwyb, hip_z - thigh_l), -0.78, e18},
      {15, 16, Axis::y, V(0, -dwyb, ankle_pitch_z), -1, 1},
      {16, 17, Axis::x, V(0, -dwyc, ankle_pitch_z - dhd), -1, 1},
  }};
}

Eigen::Vector3d axisVector(Axis a) {
  switch (a) {
    case Axis::x:
      return Eigen::Vector3d::UnitX();
    case Axis::y:
      return Eigen::Vector3d::UnitY();
    case Axis::z:
      break;
  }
  return Eigen::Vector3d::UnitZ();
}

Eigen::Matrix3d toEigen(const dReal* r) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r[i * 4 + j];
  return m;
}

void toOde(const Eigen::Matrix3d& m, dMatrix3 r) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[i * 4 + j] = m(i, j);
    r[i * 4 + 3] = 0;
  }
}

}  // namespace

LowPass2::LowPass2(double cutoff_hz, double q, double dt) {
  const double w0 = 2 * kPi * cutoff_hz * dt;
  const double alpha = std::sin(w0) / (2 * q), c = std::cos(w0), a0 = 1 + alpha;
  b0_ = b2_ = (1 - c) / 2 / a0;
  b1_ = (1 - c) / a0;
  a1_ = -2 * c / a0;
  a2_ = (1 - alpha) / a0;
}

double LowPass2::step(double x) {
  const double y = b0_ * x + b1_ * x1_ + b2_ * x2_ - a1_ * y1_ - a2_ * y2_;
  x2_ = x1_;
  x1_ = x;
  y2_ = y1_;
  y1_ = y;
  return y;
}

HumanoidModel::HumanoidModel(const HumanoidOptions& options)
    : options_(options),
      body_filter_(options.contact_cutoff_hz, options.contact_q, options.time_step),
      head_filter_(options.contact_cutoff_hz, options.contact_q, options.time_step) {
  if (!(options_.time_step > 0)) throw std::invalid_argument("HumanoidModel: time_step must be > 0");
  if (!(options_.contact_cutoff_hz > 0) || !(options_.contact_q > 0) ||
      options_.contact_cutoff_hz >= 0.5 / options_.time_step)
    throw std::invalid_argument(
        "HumanoidModel: the contact filter needs a cutoff in (0, half the step rate) and Q > 0");
  // Collision uses per-thread scratch memory in ODE 0.16; allocating it is idempotent.
  ode::initThread();
  build();
  reset();
}

HumanoidModel::~HumanoidModel() {
  dJointGroupDestroy(contacts_);
  // The geoms belong to no space, so nothing else destroys them.
  for (dGeomID g : geoms_) dGeomDestroy(g);
  dGeomDestroy(ground_);
  ode::World w{world_, threading_};
  ode::destroyWorld(w);
}

void HumanoidModel::build() {
  const ode::World w = ode::createWorld(kGravity, kWorldCfm, options_.quick_step_iterations);
  world_ = w.world;
  threading_ = w.threading;
  contacts_ = dJointGroupCreate(0);
  // No collision space: the candidate pairs are fixed (see collideAll), so the geoms live
  // outside any space and step() tests those pairs directly.
  ground_ = dCreatePlane(nullptr, 0, 0, 1, 0);
  contact_buffer_.resize(kMaxContacts);

  const auto links = linkSpecs();
  for (int i = 0; i < kLinkCount; ++i) {
    const LinkSpec& l = links[i];
    dBodyID b = dBodyCreate(world_);
    dMass m;
    dMassSetZero(&m);
    dGeomID g = nullptr;
    const double mass = l.raw_mass * kMassScale;
    switch (l.kind) {
      case Shape::Kind::box:
        dMassSetBoxTotal(&m, mass, l.size.x(), l.size.y(), l.size.z());
        g = dCreateBox(nullptr, l.size.x(), l.size.y(), l.size.z());
        break;
      case Shape::Kind::sphere:
        dMassSetSphereTotal(&m, mass, l.size.x());
        g = dCreateSphere(nullptr, l.size.x());
        break;
      case Shape::Kind::capsule:
        dMassSetCapsuleTotal(&m, mass, l.capsule_axis == Axis::y ? 2 : 3, l.size.x(), l.size.y());
        g = dCreateCapsule(nullptr, l.size.x(), l.size.y());
        break;
    }
    dBodySetMass(b, &m);
    dGeomSetBody(g, b);
    // Bodies stay aligned with the world when standing (identity root quaternion); only the
    // shoulder capsules need their geometry turned from ODE's z axis to y.
    if (l.kind == Shape::Kind::capsule && l.capsule_axis == Axis::y) {
      dMatrix3 r;
      dRFromAxisAndAngle(r, 1, 0, 0, -kPi / 2);
      dGeomSetOffsetRotation(g, r);
    }
    bodies_[i] = b;
    geoms_[i] = g;
    standing_position_[i] = l.offset + Eigen::Vector3d(0, 0, kRootHeight);
    dBodySetPosition(b, standing_position_[i].x(), standing_position_[i].y(),
                     standing_position_[i].z());
  }

  // Joints are created in the standing pose, every joint angle 0. ODE measures a hinge's angle
  // in (-pi, pi] and decides its stops on that angle, so a stop near +-pi (the shoulders' 0.99 pi)
  // fails: pressed past pi, the angle wraps, the other stop seems violated by ~1.5 pi and the
  // solver snaps the arm around. Each hinge therefore measures from the middle of its range
  // (ODE angle = joint angle - offset), which puts both stops at least 0.25 pi from the wrap.
  const auto joints = jointSpecs();
  for (int j = 0; j < kJointCount; ++j) {
    const JointSpec& s = joints[j];
    const double lo = s.lo_pi * kPi, hi = s.hi_pi * kPi;
    zero_offset_[j] = hi - lo >= 2 * kPi - 1e-9 ? 0.0 : 0.5 * (lo + hi);
    dJointID h = dJointCreateHinge(world_, nullptr);
    dJointAttach(h, bodies_[s.parent], bodies_[s.child]);
    const Eigen::Vector3d a = s.anchor + Eigen::Vector3d(0, 0, kRootHeight);
    dJointSetHingeAnchor(h, a.x(), a.y(), a.z());
    const Eigen::Vector3d ax = axisVector(s.axis);
    dJointSetHingeAxisOffset(h, ax.x(), ax.y(), ax.z(), zero_offset_[j]);
    // Hi first keeps ODE from rejecting a lo stop above the default hi.
    dJointSetHingeParam(h, dParamHiStop, hi - zero_offset_[j]);
    dJointSetHingeParam(h, dParamLoStop, lo - zero_offset_[j]);
    dJointSetHingeParam(h, dParamFudgeFactor, kStopFudge);
    joints_[j] = h;
  }

  // Every link pair except those joined by a hinge may touch (arms against legs or body, the
  // ankles and feet of the two legs against each other); every link may touch the ground. The
  // order is the one in which ODE's simple space used to visit them (the ground, then the links
  // in creation order), so that the contact joints, and with them the solver's results, are
  // exactly those of the space.
  auto jointed = [&joints](int a, int b) {
    for (const JointSpec& s : joints)
      if ((s.parent == a && s.child == b) || (s.parent == b && s.child == a)) return true;
    return false;
  };
  pairs_.clear();
  for (int b = 0; b < kLinkCount; ++b) pairs_.push_back({-1, b});
  for (int a = 0; a < kLinkCount; ++a)
    for (int b = a + 1; b < kLinkCount; ++b)
      if (!jointed(a, b)) pairs_.push_back({a, b});
}

void HumanoidModel::reset() { reset(Eigen::Isometry3d::Identity()); }

void HumanoidModel::reset(const Eigen::Isometry3d& placement) {
  reset(placement, Eigen::VectorXd::Zero(kJointCount));
}

void HumanoidModel::reset(const Eigen::Isometry3d& placement, const Eigen::VectorXd& q) {
  if (q.size() != kJointCount)
    throw std::invalid_argument("HumanoidModel::reset: expected 17 joint angles");
  // Forward kinematics in the standing frame, where every link starts unrotated: a child is its
  // parent's transform times the turn about its hinge's line (each parent comes first).
  std::array<Eigen::Isometry3d, kLinkCount> pose;
  pose.fill(Eigen::Isometry3d::Identity());
  const auto joints = jointSpecs();
  for (int j = 0; j < kJointCount; ++j) {
    const JointSpec& js = joints[j];
    const Eigen::Vector3d a = js.anchor + Eigen::Vector3d(0, 0, kRootHeight);
    Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
    turn.translate(a);
    // ODE's hinge angle grows as the child turns backwards about the axis relative to the
    // parent; the test of a posed reset reads the angles back.
    turn.rotate(Eigen::AngleAxisd(-q[j], axisVector(js.axis)));
    turn.translate(-a);
    pose[js.child] = pose[js.parent] * turn;
  }
  // The quick stepper shuffles its constraints with ODE's one global random stream; seeding it
  // here makes each episode a function of its commands alone, so a resumed run repeats exactly.
  dRandSetSeed(1);
  for (int i = 0; i < kLinkCount; ++i) {
    const Eigen::Isometry3d world = placement * pose[i];
    const Eigen::Vector3d p = world * standing_position_[i];
    dMatrix3 r;
    toOde(world.linear(), r);
    dBodySetPosition(bodies_[i], p.x(), p.y(), p.z());
    dBodySetRotation(bodies_[i], r);
    dBodySetLinearVel(bodies_[i], 0, 0, 0);
    dBodySetAngularVel(bodies_[i], 0, 0, 0);
    dBodySetForce(bodies_[i], 0, 0, 0);
    dBodySetTorque(bodies_[i], 0, 0, 0);
    dBodyEnable(bodies_[i]);
  }
  dJointGroupEmpty(contacts_);
  targets_ = q;
  torques_.setZero();
  torque_mode_ = false;
  body_contact_ = head_contact_ = false;
  body_filter_.reset();
  head_filter_.reset();
  diverged_ = false;
  time_ = 0;
}

void HumanoidModel::setTargets(const Eigen::VectorXd& q_target) {
  if (q_target.size() != kJointCount)
    throw std::invalid_argument("HumanoidModel::setTargets: expected 17 values");
  targets_ = q_target;
  torque_mode_ = false;
}

void HumanoidModel::setTorques(const Eigen::VectorXd& torques) {
  if (torques.size() != kJointCount)
    throw std::invalid_argument("HumanoidModel::setTorques: expected 17 values");
  torques_ = torques;
  torque_mode_ = true;
}

void HumanoidModel::applyJointTorques() {
  const double lim = options_.torque_limit;
  for (int j = 0; j < kJointCount; ++j) {
    double tau;
    if (torque_mode_) {
      tau = options_.clip_direct_torques ? std::clamp(torques_[j], -lim, lim) : torques_[j];
    } else {
      const double q = hingeAngle(j);
      const double dq = dJointGetHingeAngleRate(joints_[j]);
      tau = std::clamp(options_.kp * (targets_[j] - q) - options_.kd * dq, -lim, lim);
    }
    // A NaN command must not reach ODE: it would poison every body it touches.
    if (!std::isfinite(tau)) tau = 0;
    dJointAddHingeTorque(joints_[j], tau);
  }
}

void HumanoidModel::collideAll() {
  // Axis-aligned boxes of all links, recomputed by ODE only for geoms that moved.
  std::array<std::array<dReal, 6>, kLinkCount> box;
  for (int i = 0; i < kLinkCount; ++i) dGeomGetAABB(geoms_[i], box[i].data());
  for (const CollisionPair& p : pairs_) {
    const std::array<dReal, 6>& b = box[p.b];
    if (p.a < 0) {
      // The ground is the plane z = 0: a link whose box is clearly above it has no contact
      // (the margin leaves the exact decision near z = 0 to ODE's collider).
      if (b[4] > 1e-9) continue;
      collide(ground_, geoms_[p.b]);
      continue;
    }
    const std::array<dReal, 6>& a = box[p.a];
    if (a[0] > b[1] || a[1] < b[0] || a[2] > b[3] || a[3] < b[2] || a[4] > b[5] || a[5] < b[4])
      continue;
    collide(geoms_[p.a], geoms_[p.b]);
  }
}

void HumanoidModel::collide(dGeomID a, dGeomID b) {
  dContact* c = contact_buffer_.data();
  const int n = dCollide(a, b, kMaxContacts, &c[0].geom, sizeof(dContact));
  if (n <= 0) return;
  if (a == ground_) {
    if (b == geoms_[kBodyLink]) body_touch_ = true;
    if (b == geoms_[kHeadLink]) head_touch_ = true;
  }
  dBodyID ba = dGeomGetBody(a);
  dBodyID bb = dGeomGetBody(b);
  for (int i = 0; i < n; ++i) {
    c[i].surface = {};
    c[i].surface.mode = dContactBounce | dContactSoftCFM;
    c[i].surface.mu = dInfinity;
    c[i].surface.bounce = kBounce;
    c[i].surface.bounce_vel = 0;
    c[i].surface.soft_cfm = kSoftCfm;
    dJointID cj = dJointCreateContact(world_, contacts_, &c[i]);
    dJointAttach(cj, ba, bb);
  }
}

bool HumanoidModel::physicsDiverged() const {
  for (dBodyID b : bodies_) {
    const dReal* p = dBodyGetPosition(b);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[k]) || !std::isfinite(v[k]) || !std::isfinite(w[k])) return true;
    }
    if (Eigen::Vector3d(v[0], v[1], v[2]).norm() > kMaxLinearSpeed) return true;
    if (Eigen::Vector3d(w[0], w[1], w[2]).norm() > kMaxAngularSpeed) return true;
  }
  return false;
}

namespace {
std::atomic<std::int64_t> g_stepping_ns{0};
}  // namespace

double HumanoidModel::steppingSeconds() { return 1e-9 * static_cast<double>(g_stepping_ns.load()); }

void HumanoidModel::step(double dt_total) {
  body_contact_ = head_contact_ = false;
  if (diverged_ || !(dt_total > 0)) return;
  const auto t0 = std::chrono::steady_clock::now();
  struct Clocked {
    std::chrono::steady_clock::time_point t0;
    ~Clocked() {
      g_stepping_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::steady_clock::now() - t0).count();
    }
  } clocked{t0};
  const long n = std::max(1L, std::lround(dt_total / options_.time_step));
  for (long k = 0; k < n; ++k) {
    applyJointTorques();
    body_touch_ = head_touch_ = false;
    collideAll();
    if (options_.filter_contacts) {
      const double th = options_.contact_threshold;
      body_contact_ = body_filter_.step(body_touch_ ? 1.0 : 0.0) > th || body_contact_;
      head_contact_ = head_filter_.step(head_touch_ ? 1.0 : 0.0) > th || head_contact_;
    } else {
      body_contact_ = body_contact_ || body_touch_;
      head_contact_ = head_contact_ || head_touch_;
    }
    if (options_.quick_step)
      dWorldQuickStep(world_, options_.time_step);
    else
      dWorldStep(world_, options_.time_step);
    dJointGroupEmpty(contacts_);
    time_ += options_.time_step;
    // Stop before a blow-up turns into NaN inside ODE, whose behaviour is then undefined.
    if (physicsDiverged()) {
      diverged_ = true;
      return;
    }
  }
}

Eigen::VectorXd HumanoidModel::jointAngles() const {
  Eigen::VectorXd q(kJointCount);
  for (int j = 0; j < kJointCount; ++j) q[j] = hingeAngle(j);
  return q;
}

double HumanoidModel::hingeAngle(int j) const {
  return dJointGetHingeAngle(joints_[j]) + zero_offset_[j];
}

Eigen::VectorXd HumanoidModel::jointVelocities() const {
  Eigen::VectorXd dq(kJointCount);
  for (int j = 0; j < kJointCount; ++j) dq[j] = dJointGetHingeAngleRate(joints_[j]);
  return dq;
}

Eigen::VectorXd HumanoidModel::state() const {
  Eigen::VectorXd x(kStateDim);
  dBodyID root = bodies_[kBodyLink];
  const dReal* p = dBodyGetPosition(root);
  const dReal* q = dBodyGetQuaternion(root);
  const dReal* v = dBodyGetLinearVel(root);
  const dReal* w = dBodyGetAngularVel(root);
  for (int k = 0; k < 3; ++k) {
    x[k] = p[k];
    x[7 + k] = v[k];
    x[10 + k] = w[k];
  }
  for (int k = 0; k < 4; ++k) x[3 + k] = q[k];
  x.segment(13, kJointCount) = jointAngles();
  x.segment(13 + kJointCount, kJointCount) = jointVelocities();
  return x;
}

double HumanoidModel::bodyHeight() const { return dBodyGetPosition(bodies_[kBodyLink])[2]; }

bool HumanoidModel::unstable() const {
  if (diverged_ || physicsDiverged()) return true;
  const Eigen::VectorXd q = jointAngles();
  const Eigen::VectorXd dq = jointVelocities();
  if (!q.allFinite() || !dq.allFinite()) return true;
  for (int j = 0; j < kJointCount; ++j) {
    if (std::abs(dq[j]) > kMaxJointSpeed) return true;
    const JointRange r = jointRange(j);
    // Full-turn ranges have no effective stop (ODE angles wrap at +-pi).
    if (r.hi - r.lo >= 2 * kPi - 1e-9) continue;
    if (q[j] < r.lo - kMaxStopOvershoot || q[j] > r.hi + kMaxStopOvershoot) return true;
  }
  return false;
}

LinkMass HumanoidModel::linkMass(int link) const {
  if (link < 0 || link >= kLinkCount) throw std::out_of_range("HumanoidModel::linkMass");
  dMass m;
  dBodyGetMass(bodies_[link], &m);
  LinkMass out;
  out.mass = m.mass;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.inertia(i, j) = m.I[i * 4 + j];
  return out;
}

double HumanoidModel::totalMass() const {
  double total = 0;
  for (dBodyID b : bodies_) {
    dMass m;
    dBodyGetMass(b, &m);
    total += m.mass;
  }
  return total;
}

JointRange HumanoidModel::jointRange(int i) {
  if (i < 0 || i >= kJointCount) throw std::out_of_range("HumanoidModel::jointRange");
  const JointSpec s = jointSpecs()[i];
  return {s.lo_pi * kPi, s.hi_pi * kPi};
}

std::vector<Shape> HumanoidModel::shapes() const {
  const auto links = linkSpecs();
  std::vector<Shape> out;
  out.reserve(kLinkCount);
  for (int i = 0; i < kLinkCount; ++i) {
    Shape s;
    s.kind = links[i].kind;
    s.link = i;
    s.size = links[i].size;
    s.rotation = toEigen(dGeomGetRotation(geoms_[i]));
    const dReal* p = dGeomGetPosition(geoms_[i]);
    s.position = Eigen::Vector3d(p[0], p[1], p[2]);
    out.push_back(s);
  }
  return out;
}

}  // namespace skygraph::humanoid
