#include "nodes/bf/spring_damper.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace skygraph::bf {
namespace {

// Verlet-list skin as a fraction of r, and the share of it used before a rebuild.
constexpr double kSkin = 0.3;
constexpr double kSkinUse = 0.9;
// Iterations between two polls of the cancel check (K = 600, D = 7: about 5 ms).
constexpr int kCancelEvery = 64;

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("springDamperAllocation: " + what);
}

void requirePositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream s;
    s << name << " must be finite and > 0, got " << value;
    fail(s.str());
  }
}

void validate(const SpringDamperSpec& spec) {
  if (spec.count < 1) fail("count must be >= 1, got " + std::to_string(spec.count));
  if (spec.min.size() == 0 || spec.min.size() != spec.max.size()) {
    fail("min and max must have the same size > 0, got " + std::to_string(spec.min.size()) +
         " and " + std::to_string(spec.max.size()));
  }
  bool bounded = false;
  for (Eigen::Index d = 0; d < spec.min.size(); ++d) {
    if (!std::isfinite(spec.min(d)) || !std::isfinite(spec.max(d))) {
      fail("min/max of dimension " + std::to_string(d) + " is not finite");
    }
    if (spec.max(d) < spec.min(d)) fail("max < min in dimension " + std::to_string(d));
    bounded = bounded || spec.min(d) != spec.max(d);
  }
  // With no bounded dimension nothing stops the radius growing at f_ri.
  if (!bounded) fail("every dimension has min == max; at least one must be bounded");
  if (!std::isfinite(spec.initial_radius) || spec.initial_radius < 0.0) {
    fail("initial_radius must be finite and >= 0 (0 = automatic)");
  }
  requirePositive(spec.spring, "spring (K_sp)");
  requirePositive(spec.margin, "margin (F_m)");
  requirePositive(spec.radius_force, "radius_force (f_ri)");
  requirePositive(spec.radius_damping, "radius_damping (D_r)");
  requirePositive(spec.sphere_damping, "sphere_damping (D_s)");
  requirePositive(spec.radius_mass, "radius_mass (m_r)");
  requirePositive(spec.sphere_mass, "sphere_mass (m_s)");
  requirePositive(spec.time_step, "time_step (dt)");
  requirePositive(spec.sigma_factor, "sigma_factor (F_Sigma)");
  requirePositive(spec.tolerance, "tolerance");
  if (spec.max_iterations < 1) {
    fail("max_iterations must be >= 1, got " + std::to_string(spec.max_iterations));
  }
}

// Radius of one of K equal balls, in the bounded dimensions, that together have the box's volume.
double automaticRadius(const SpringDamperSpec& spec) {
  double log_volume = 0.0;
  int dims = 0;
  for (Eigen::Index d = 0; d < spec.min.size(); ++d) {
    if (spec.min(d) == spec.max(d)) continue;
    log_volume += std::log(spec.max(d) - spec.min(d));
    ++dims;
  }
  // log of the unit n-ball volume pi^(n/2) / Gamma(n/2 + 1)
  const double n = dims;
  const double log_unit_ball = 0.5 * n * std::log(std::numbers::pi) - std::lgamma(0.5 * n + 1.0);
  return std::exp((log_volume - std::log(double(spec.count)) - log_unit_ball) / n);
}

}  // namespace

SpringDamperResult springDamperAllocation(const SpringDamperSpec& spec,
                                          const UniformSource& uniform,
                                          const CancelCheck& cancelled) {
  return springDamperRelax(spec, springDamperStart(spec, uniform), cancelled);
}

Eigen::MatrixXd springDamperStart(const SpringDamperSpec& spec, const UniformSource& uniform) {
  validate(spec);
  const Eigen::Index dim = spec.min.size();
  // Line 1. Column i is sphere i, so the pair loop reads contiguous memory.
  Eigen::MatrixXd pos(dim, spec.count);
  for (Eigen::Index i = 0; i < spec.count; ++i) {
    for (Eigen::Index d = 0; d < dim; ++d) {
      const double u = uniform();
      if (!(u >= 0.0 && u <= 1.0)) {
        std::ostringstream s;
        s << "uniform source returned " << u << ", outside [0,1]";
        fail(s.str());
      }
      pos(d, i) = spec.min(d) + u * (spec.max(d) - spec.min(d));
    }
  }
  return pos;
}

SpringDamperResult springDamperRelax(const SpringDamperSpec& spec, const Eigen::MatrixXd& centers,
                                     const CancelCheck& cancelled) {
  validate(spec);
  const Eigen::Index dim = spec.min.size();
  const Eigen::Index k_count = spec.count;
  if (centers.rows() != dim || centers.cols() != k_count) {
    fail("the initial centers are " + std::to_string(centers.rows()) + "x" +
         std::to_string(centers.cols()) + ", expected " + std::to_string(dim) + "x" +
         std::to_string(k_count));
  }

  Eigen::Index first_bounded = 0;
  while (spec.min(first_bounded) == spec.max(first_bounded)) ++first_bounded;

  Eigen::MatrixXd pos = centers;
  Eigen::MatrixXd vel = Eigen::MatrixXd::Zero(dim, k_count);
  Eigen::MatrixXd force(dim, k_count);
  double r = spec.initial_radius > 0.0 ? spec.initial_radius : automaticRadius(spec);
  double v_r = 0.0;

  const double k_sp = spec.spring;
  const double dt = spec.time_step;
  const double tol2 = spec.tolerance * spec.tolerance;
  // |dt f / m| < tol  <=>  |f|^2 < (tol m / dt)^2
  const double sphere_force_tol2 = tol2 * (spec.sphere_mass / dt) * (spec.sphere_mass / dt);
  const double radius_force_tol = spec.tolerance * spec.radius_mass / dt;

  // Verlet list: pairs closer than 2 r_list + skin, stored per i1 in increasing i2. Evaluating
  // only those, in that order, does exactly the arithmetic of the full O(K^2) loop of lines 6-13,
  // since the skipped pairs have d >= 2r and contribute nothing.
  std::vector<Eigen::Index> start(static_cast<std::size_t>(k_count) + 1);
  std::vector<Eigen::Index> partner;
  Eigen::MatrixXd pos_list;
  double r_list = 0.0;
  double skin = 0.0;
  bool stale = true;
  const auto buildList = [&] {
    r_list = r;
    skin = kSkin * r;
    const double cut = 2.0 * r_list + skin;
    const double cut2 = cut * cut;
    partner.clear();
    for (Eigen::Index i1 = 0; i1 < k_count; ++i1) {
      start[static_cast<std::size_t>(i1)] = static_cast<Eigen::Index>(partner.size());
      const double* p1 = pos.col(i1).data();
      for (Eigen::Index i2 = i1 + 1; i2 < k_count; ++i2) {
        const double* p2 = pos.col(i2).data();
        double d2 = 0.0;
        for (Eigen::Index d = 0; d < dim; ++d) {
          const double diff = p2[d] - p1[d];
          d2 += diff * diff;
        }
        if (d2 < cut2) partner.push_back(i2);
      }
    }
    start[static_cast<std::size_t>(k_count)] = static_cast<Eigen::Index>(partner.size());
    pos_list = pos;
    stale = false;
  };

  SpringDamperResult result;
  for (int iter = 1; iter <= spec.max_iterations; ++iter) {
    if (cancelled && iter % kCancelEvery == 0 && cancelled()) throw AllocationCancelled();
    // A skipped pair gets closer by at most twice the largest move while 2r grows by 2 (r - r_list);
    // rebuilding before that uses up the skin (with slack for rounding) keeps it safely skipped.
    if (!stale) {
      const double moved = std::sqrt((pos - pos_list).colwise().squaredNorm().maxCoeff());
      stale = 2.0 * moved + 2.0 * std::max(0.0, r - r_list) >= kSkinUse * skin;
    }
    if (stale) buildList();

    // Lines 3-26.
    double f_r = 0.0;
    force.setZero();
    const double two_r = 2.0 * r;
    const double four_r2 = two_r * two_r;
    for (Eigen::Index i1 = 0; i1 < k_count; ++i1) {
      const double* p1 = pos.col(i1).data();
      double* f1 = force.col(i1).data();
      const Eigen::Index end = start[static_cast<std::size_t>(i1) + 1];
      for (Eigen::Index n = start[static_cast<std::size_t>(i1)]; n < end; ++n) {
        const Eigen::Index i2 = partner[static_cast<std::size_t>(n)];
        const double* p2 = pos.col(i2).data();
        double d2 = 0.0;
        for (Eigen::Index d = 0; d < dim; ++d) {
          const double diff = p2[d] - p1[d];
          d2 += diff * diff;
        }
        if (!(d2 < four_r2)) continue;
        const double dist = std::sqrt(d2);
        double* f2 = force.col(i2).data();
        if (dist > 0.0) {
          const double scale = k_sp * (two_r - dist) / dist;
          for (Eigen::Index d = 0; d < dim; ++d) {
            const double f = scale * (p2[d] - p1[d]);
            f1[d] -= f;
            f2[d] += f;
          }
        } else {
          // Coincident centers have no direction (line 10 divides by 0); separate them along a
          // bounded axis so the result stays finite and deterministic.
          f1[first_bounded] -= k_sp * two_r;
          f2[first_bounded] += k_sp * two_r;
        }
        f_r = std::max(f_r, k_sp * (two_r - dist));
      }
      for (Eigen::Index d = 0; d < dim; ++d) {
        if (spec.min(d) == spec.max(d)) continue;
        const double lo = k_sp * ((spec.min(d) + spec.margin * r) - p1[d]);
        if (lo > 0.0) {
          f1[d] += lo;
          f_r = std::max(f_r, lo);
        }
        const double hi = k_sp * (p1[d] - (spec.max(d) - spec.margin * r));
        if (hi > 0.0) {
          f1[d] -= hi;
          f_r = std::max(f_r, hi);
        }
      }
      const double* v1 = vel.col(i1).data();
      for (Eigen::Index d = 0; d < dim; ++d) f1[d] -= spec.sphere_damping * v1[d];
    }
    f_r = spec.radius_force - f_r;
    f_r -= spec.radius_damping * v_r;

    // Lines 28-34, in that order: positions move with the old velocities.
    r += dt * v_r;
    v_r += dt * f_r / spec.radius_mass;
    pos += dt * vel;
    vel += (dt / spec.sphere_mass) * force;
    if (r < 0.0) r = 0.0;

    // Line 35, see SpringDamperSpec::tolerance.
    result.iterations = iter;
    if (std::abs(v_r) < spec.tolerance && std::abs(f_r) < radius_force_tol &&
        vel.colwise().squaredNorm().maxCoeff() < tol2 &&
        force.colwise().squaredNorm().maxCoeff() < sphere_force_tol2) {
      result.converged = true;
      break;
    }
  }

  result.radius = r;
  result.centers.reserve(static_cast<std::size_t>(k_count));
  for (Eigen::Index i = 0; i < k_count; ++i) result.centers.emplace_back(pos.col(i));
  return result;
}

std::vector<Gaussian> springDamperGaussians(const SpringDamperResult& result, double sigma_factor) {
  if (result.centers.empty()) throw std::invalid_argument("springDamperGaussians: no centers");
  if (!std::isfinite(sigma_factor) || sigma_factor <= 0.0) {
    throw std::invalid_argument("springDamperGaussians: sigma_factor must be finite and > 0");
  }
  if (!std::isfinite(result.radius) || result.radius <= 0.0) {
    throw std::invalid_argument("springDamperGaussians: radius must be finite and > 0");
  }
  const Eigen::Index dim = result.centers.front().size();
  const double sd = sigma_factor * result.radius;
  std::vector<Gaussian> bfs;
  bfs.reserve(result.centers.size());
  for (const Eigen::VectorXd& c : result.centers) {
    if (c.size() != dim) {
      throw std::invalid_argument("springDamperGaussians: centers have different dimensions");
    }
    bfs.push_back({c, Eigen::MatrixXd::Identity(dim, dim) * (sd * sd)});
  }
  return bfs;
}

}  // namespace skygraph::bf
