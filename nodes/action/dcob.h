#pragma once

#include <Eigen/Core>
#include <vector>

#include "nodes/action/bftrans.h"

namespace skygraph::action {

// An element (g, k) of I x K, by position: m indexes the interval factors, k the BFs.
struct DcobAction {
  Eigen::Index m = 0;
  Eigen::Index k = 0;
};

// The discrete action set A = I x K of section 4.3 (algorithm 2). Index a = k |I| + m: the
// interval factor runs fastest, as in SkyAI's DCOB module, so the actions aiming at one BF sit
// together.
class DCOB {
 public:
  // Copies the BF centers C_p(mu_k) from bftrans. Throws std::invalid_argument if I is empty or
  // holds a g that is not positive and finite.
  DCOB(std::vector<double> I, const BFTrans& bftrans);

  Eigen::Index size() const { return static_cast<Eigen::Index>(I_.size()) * K_; }
  const std::vector<double>& interval_factors() const { return I_; }

  // Throw std::out_of_range outside the set.
  Eigen::Index index(DcobAction action) const;
  DcobAction action(Eigen::Index a) const;
  double interval_factor(Eigen::Index a) const;
  // C_p(mu_k), line 1 of algorithm 2.
  const Eigen::VectorXd& target(Eigen::Index a) const;

  // Algorithm 2: starts bftrans with u_n = (g, C_p(mu_k)).
  void start(Eigen::Index a, const Eigen::Ref<const Eigen::VectorXd>& x_n,
             const Eigen::Ref<const Eigen::VectorXd>& phi, BFTrans& bftrans) const;

 private:
  std::vector<double> I_;
  Eigen::Index K_;
  std::vector<Eigen::VectorXd> targets_;
};

// (g_m^s, g_m^e) of eq. 4.9.
struct IntervalRange {
  double g_s = 0.0;
  double g_e = 0.0;
};

// WF-DCOB's control wires (section 4.4): one per DCOB action, in DCOB's order, wire i pairing
// range m with BF k. A wire's continuous action is U_i = (g_i, q_trg_i), of size 1 + dim(Q).
class WFDCOB {
 public:
  // The m-th range stands for the m-th interval factor of DCOB; the thesis's I of eq. 4.24
  // shares endpoints with I_R of eq. 4.26, so "the range which includes g" is taken by position.
  // Throws std::invalid_argument if I_R is empty or a range breaks 0 < g_s <= g_e.
  WFDCOB(std::vector<IntervalRange> I_R, const BFTrans& bftrans);

  Eigen::Index size() const { return static_cast<Eigen::Index>(I_R_.size()) * K_; }
  Eigen::Index dimension() const { return 1 + dim_q_; }
  const std::vector<IntervalRange>& interval_ranges() const { return I_R_; }
  DcobAction wire(Eigen::Index i) const;

  // Eq. 4.10: g_i = (g_s + g_e) / 2, q_trg_i = C_p(mu_k).
  void initialize(Eigen::Index i, Eigen::Ref<Eigen::VectorXd> U_i) const;

  // Eq. 4.11, applied after each RL update: g_i is clamped to [g_s, g_e] and q_trg_i is scaled
  // back onto the boundary of the ball of radius d_n(k) around C_p(mu_k). The text says
  // "hypersphere" but eq. 4.11 measures with the max norm, so the ball is a hypercube; the
  // formula is what is coded. U_i must be finite. Does not allocate.
  void constrain(Eigen::Index i, Eigen::Ref<Eigen::VectorXd> U_i) const;

  // Algorithm 1 with u_n = U_i.
  static void start(const Eigen::Ref<const Eigen::VectorXd>& U_i,
                    const Eigen::Ref<const Eigen::VectorXd>& x_n,
                    const Eigen::Ref<const Eigen::VectorXd>& phi, BFTrans& bftrans);

 private:
  void checkWire(Eigen::Index i, Eigen::Index U_size) const;

  std::vector<IntervalRange> I_R_;
  Eigen::Index K_;
  Eigen::Index dim_q_;
  std::vector<Eigen::VectorXd> centers_;
  Eigen::VectorXd d_n_;
};

}  // namespace skygraph::action
