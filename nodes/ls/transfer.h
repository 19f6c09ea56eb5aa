// The transfers of behavior modules (thesis sections 6.5.1-6.5.3) on plain data: the BFs and
// the wire-fitting parameters of a WF-DCOB behavior, mapped for LS-accelerating (eqs. 6.8-6.12)
// and LS-freeing (eqs. 6.13-6.19). The node that builds the modules reads and writes these.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "nodes/action/dcob.h"
#include "nodes/bf/ngnet.h"
#include "nodes/ls/ls_fusion.h"

namespace skygraph::ls {

// Wire-fitting's parameters of a behavior: theta_i and U_i = (g_i, q_trg_i) for each wire i.
struct WirePolicy {
  std::vector<Eigen::VectorXd> theta;
  std::vector<Eigen::VectorXd> U;
};

// --- LS-accelerating (6.5.2) -----------------------------------------------------------------

// Eqs. 6.8-6.10: theta copied, g_i multiplied by f_accel, q_trg_i copied.
WirePolicy accelerate(const WirePolicy& src, double f_accel);
// Eqs. 6.11-6.12: both ends of every constraint range multiplied by f_accel.
std::vector<action::IntervalRange> accelerate(const std::vector<action::IntervalRange>& I_R,
                                              double f_accel);

// --- LS-freeing (6.5.3) ----------------------------------------------------------------------

// Freeing from a command space with coupling C_src (u_w = C_src u) to one with C_dest is
// possible when every command of src is a command of dest: C_dest C_dest^# C_src = C_src
// (to a relative tolerance), and dest has more dimensions (freeing goes to larger DoF).
bool freeable(const Eigen::MatrixXd& C_src, const Eigen::MatrixXd& C_dest);

// Every possible direction between the named couplings, in the order given (src, then dest).
std::vector<FreeingDirection> freeingDirections(
    const std::vector<std::pair<std::string, Eigen::MatrixXd>>& couplings);

// Eq. 6.13: D_U = C_dest^# C_src.
Eigen::MatrixXd commandFreeing(const Eigen::MatrixXd& C_src, const Eigen::MatrixXd& C_dest);

// Eq. 6.14 for states x = C_X x_w. As printed, D_X = C_X,dest^# C_X,src does not multiply out
// (C_X maps the whole state to the reduced one), so the mapping is taken as what eq. 6.13 is for
// commands: expand the source state to the whole body and reduce it as dest reads it,
// D_X = C_X,dest E_src, where E_src expands a src state (E_src = C_src for joint angles, whose
// whole-body angles are C_src q when the robot follows src's couplings). With the mean
// convention (C_X,dest = C_dest^#) this is exactly eq. 6.13's form.
Eigen::MatrixXd stateFreeing(const Eigen::MatrixXd& C_X_dest, const Eigen::MatrixXd& E_src);

// Eqs. 6.15-6.16: mu' = D_X mu and Sigma' = D_X Sigma D_X^T. When dest has more dimensions,
// D_X Sigma D_X^T is singular: it gives the BF no extent along the freed directions, and a
// Gaussian cannot be evaluated there. So the freed directions (the complement of D_X's range,
// projector P = I - D_X D_X^#) get `freed_sigma` (dest's default BF covariance, say):
// Sigma' = D_X Sigma D_X^T + P freed_sigma P. On the states src can reach (x' = D_X x) the two
// terms do not mix, so every BF's value there, and with it Q, is the source's.
// Throws std::invalid_argument on mismatched sizes.
std::vector<bf::Gaussian> freeBFs(const std::vector<bf::Gaussian>& src, const Eigen::MatrixXd& D_X,
                                  const Eigen::MatrixXd& freed_sigma);

// Eqs. 6.17-6.19: theta copied, g_i copied, q_trg_i mapped by D_U. I_R is not changed.
WirePolicy freeWires(const WirePolicy& src, const Eigen::MatrixXd& D_U);

}  // namespace skygraph::ls
