// The reduced DoF configurations of thesis section 2.4.2 (figure 2.4): x = C_X x_w and
// u_w = C_U u, with the state of eq. 6.20 for each.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace skygraph::humanoid {

// Where the parts of the 47-value whole-body state x_w sit (HumanoidModel::state()).
namespace whole {
inline constexpr int kPosition = 0;         // c_0x, c_0y, c_0z
inline constexpr int kQuaternion = 3;       // q_w, q_x, q_y, q_z
inline constexpr int kVelocity = 7;         // dc_0x, dc_0y, dc_0z
inline constexpr int kAngularVelocity = 10; // omega_x, omega_y, omega_z
inline constexpr int kJointAngles = 13;     // q_0 .. q_16
inline constexpr int kJointVelocities = 30; // dq_0 .. dq_16
}  // namespace whole

// One reduced joint: the whole-body joints it drives, each with the sign of its share, so that
// mirrored roll joints move symmetrically.
struct JointGroup {
  std::vector<int> joints;
  std::vector<double> signs;
};

// The couplings of configuration `dof` (3, 4, 5, 6, 7 or 16); throws std::invalid_argument for
// any other number.
std::vector<JointGroup> dofGroups(int dof);
// C_U: 17 x N_D, u_w = C_U u; a joint in no group keeps target 0.
Eigen::MatrixXd couplingMatrix(const std::vector<JointGroup>& groups);

// Problems of a C_U given by hand (wrong size, a joint in two groups, an empty group, a
// non-finite entry); empty when it is usable.
std::vector<std::string> checkCouplingMatrix(const Eigen::MatrixXd& C_U);

// How a coupled group's angle is read off the robot. SkyAI reads one representative joint per
// group (the first: q1 for the arms, q8 for the hips, q9 for the knees in 3-DoF); the mean of
// the group's joints is the least-squares inverse of C_U, but once one joint of a group reaches
// its stop the mean no longer follows the others.
enum class StateConvention { representative, mean };

// The reduction of joint angles: q_ND = C_q q. Mean: C_q = C_U^# (for a joint in one group with
// sign s, the group's angle is the mean of s * q_j); representative: s * q_j of the group's
// first joint (its first nonzero row of C_U).
Eigen::MatrixXd jointReduction(const Eigen::MatrixXd& C_U,
                               StateConvention convention = StateConvention::mean);

// C_X of eq. 6.20: x = (c_0z, quaternion, q_ND, dc_0, omega, dq_ND), 11 + 2 N_D rows x 47.
Eigen::MatrixXd stateReduction(const Eigen::MatrixXd& C_U,
                               StateConvention convention = StateConvention::mean);
inline int reducedStateDim(int n_d) { return 11 + 2 * n_d; }
// Offsets of q_ND and dq_ND inside the eq. 6.20 state.
inline int reducedAnglesAt() { return 5; }
inline int reducedVelocitiesAt(int n_d) { return 11 + n_d; }

}  // namespace skygraph::humanoid
