#pragma once

#include <Eigen/Core>
#include <functional>
#include <stdexcept>
#include <vector>

#include "nodes/bf/ngnet.h"

namespace skygraph::bf {

// Spring-damper allocation (section 2.3.2, appendix A, algorithm 6). Defaults are the thesis's
// typical values. The constants are absolute, not relative to the box: at convergence the deepest
// overlap (sphere-sphere 2r - d, or a center's intrusion into the margin F_m r) equals f_ri / K_sp
// (0.1 by default), so use a box whose scale makes that small against r (e.g. radians).
struct SpringDamperSpec {
  int count = 0;  // K
  // The box. A dimension with min == max is not bounded (alg. 6 line 15); every center keeps that
  // coordinate and it does not count for the automatic initial radius.
  Eigen::VectorXd min;
  Eigen::VectorXd max;
  // Line 1's "proper value". 0 = automatic: the radius at which K balls have the volume of the
  // box's bounded dimensions. Converged radii measured 1.0-1.25x that (spheres overhang the box
  // by (1 - F_m) r), so the start is close and the springs do not begin far from equilibrium.
  double initial_radius = 0.0;
  double spring = 1.0;           // K_sp
  double margin = 0.2;           // F_m
  double radius_force = 0.1;     // f_ri
  double radius_damping = 10.0;  // D_r
  double sphere_damping = 2.0;   // D_s
  double radius_mass = 5.0;      // m_r
  double sphere_mass = 5.0;      // m_s
  double time_step = 0.1;        // dt
  double sigma_factor = 0.6;     // F_Sigma of eq. A.2; pass it to springDamperGaussians
  // A cap: the relaxation is slow (jammed spheres keep rearranging while r creeps up). 50000 is
  // about 4 s for K = 600, D = 7.
  int max_iterations = 50000;
  // "Until converging": after an iteration's update, |v_r|, every |v_s[i]|, and the velocity change
  // the next step would make from this iteration's forces (dt |f_r| / m_r, dt |f_s[i]| / m_s) are
  // all below this. Checking the forces too keeps the zero initial velocities from passing.
  // At convergence the deepest overlap is f_ri / K_sp within tolerance (m_r / dt + D_r) / K_sp.
  double tolerance = 1e-3;
};

struct SpringDamperResult {
  double radius = 0.0;
  std::vector<Eigen::VectorXd> centers;
  int iterations = 0;  // repeat-loop passes run
  bool converged = false;
};

// Polled during a long allocation; true gives up (the graph it is for is being closed).
using CancelCheck = std::function<bool()>;

// Thrown by an allocation whose CancelCheck returned true.
struct AllocationCancelled : std::runtime_error {
  AllocationCancelled() : std::runtime_error("the spring-damper allocation was cancelled") {}
};

// Algorithm 6. Initial centers are min + U[0,1) (max - min), drawn sphere by sphere, dimension by
// dimension, so the result is a deterministic function of the spec and the uniform sequence.
// Throws std::invalid_argument on count < 1, empty or mismatched min/max, max < min, no bounded
// dimension, non-finite values, non-positive constants, max_iterations < 1, or a draw outside [0,1].
SpringDamperResult springDamperAllocation(const SpringDamperSpec& spec,
                                          const UniformSource& uniform,
                                          const CancelCheck& cancelled = {});

// Line 1 alone: the initial centers (column i is sphere i) as springDamperAllocation draws them.
// Throws like springDamperAllocation.
Eigen::MatrixXd springDamperStart(const SpringDamperSpec& spec, const UniformSource& uniform);

// Lines 2-35 from those centers (D x K); a deterministic function of spec and start.
// `cancelled`, when set, is polled every few iterations.
SpringDamperResult springDamperRelax(const SpringDamperSpec& spec, const Eigen::MatrixXd& centers,
                                     const CancelCheck& cancelled = {});

// Eq. A.1, A.2: mu_k = p_s[k], Sigma_k = (sigma_factor r)^2 I.
// Throws std::invalid_argument on no centers, sigma_factor <= 0 or non-finite, or r <= 0.
std::vector<Gaussian> springDamperGaussians(const SpringDamperResult& result, double sigma_factor);

}  // namespace skygraph::bf
