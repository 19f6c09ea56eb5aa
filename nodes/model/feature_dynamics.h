// Dynamics models in the feature space of a set of BFs (chapter 5): phi' ~ F_a phi(x) (eq. 5.1)
// learned directly (the Simple model, algorithm 3 line 13), or composed of a feature-space and a
// linear state-space model (MixFS, eqs. 5.5-5.8, learned by algorithm 4). Planning (Dyna-MG)
// reads F_a through transitionMatrix(), computed only when it is asked for after a change (the
// per-action flag of section 5.3.3) and kept inside the constraints of section 5.3.3.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/core/json_value.h"
#include "nodes/bf/ngnet.h"

namespace skygraph::model {

class FeatureDynamics {
 public:
  // Throws std::invalid_argument unless both sizes are >= 1.
  FeatureDynamics(Eigen::Index feature_size, int action_count, bool constrain);
  virtual ~FeatureDynamics() = default;

  Eigen::Index featureSize() const { return feature_size_; }
  int actionCount() const { return action_count_; }
  // Whether update() and predict() read the state x (MixFS) or the features alone (Simple).
  virtual bool usesState() const = 0;

  // Learns from one transition x --a--> x_next with step size alpha. Marks F_a for
  // recomputation. Throws std::invalid_argument on a wrong size or action.
  virtual void update(const Eigen::VectorXd& x, const Eigen::VectorXd& phi, int a,
                      const Eigen::VectorXd& x_next, const Eigen::VectorXd& phi_next,
                      double alpha) = 0;
  // Whether the last update() added only finite numbers (so finite parameters stay finite).
  virtual bool lastUpdateFinite() const = 0;
  // The model's estimate of phi(x') after a at x (eq. 5.1 or 5.7), without the constraint.
  virtual void predict(const Eigen::VectorXd& x, const Eigen::VectorXd& phi, int a,
                       Eigen::VectorXd& phi_next) const = 0;

  // F_a for planning: column i is where feature i goes by a (eq. 5.6), clipped to [0, 1] with
  // each column's sum at most 1 (section 5.3.3) when constrained. Computed on demand.
  const Eigen::MatrixXd& transitionMatrix(int a);
  // How many times some F_a was computed: at most once per update that changed it.
  long extractions() const { return extractions_; }
  bool constrained() const { return constrain_; }

  // Learned parameters, for checkpoints; load() throws std::invalid_argument on a wrong shape.
  virtual Json save() const = 0;
  virtual void load(const Json& j) = 0;

 protected:
  // F_a from the current parameters (eq. 5.6), before the constraint.
  virtual void computeTransition(int a, Eigen::MatrixXd& f) = 0;
  void checkAction(int a) const;
  void checkFeatures(const Eigen::VectorXd& phi, const char* what) const;
  void markChanged(int a) { fresh_[static_cast<size_t>(a)] = false; }
  void markAllChanged();

 private:
  Eigen::Index feature_size_;
  int action_count_;
  bool constrain_;
  std::vector<Eigen::MatrixXd> planning_;  // F_a as planning reads it
  std::vector<bool> fresh_;                // flag_a of section 5.3.3
  long extractions_ = 0;
};

// Section 5.3.3's constraint: every element into [0, 1], then each column scaled to sum to 1
// when its sum exceeds 1.
void constrainTransition(Eigen::MatrixXd& f);

// The Simple model: F_a learned by F_a += alpha (phi' - F_a phi) phi^T (algorithm 3, line 13),
// from F_a = 0; when constrained, the learned F_a itself is kept inside section 5.3.3's
// constraint after each update.
class SimpleDynamics final : public FeatureDynamics {
 public:
  SimpleDynamics(Eigen::Index feature_size, int action_count, bool constrain);

  bool usesState() const override { return false; }
  void update(const Eigen::VectorXd& x, const Eigen::VectorXd& phi, int a,
              const Eigen::VectorXd& x_next, const Eigen::VectorXd& phi_next,
              double alpha) override;
  void predict(const Eigen::VectorXd& x, const Eigen::VectorXd& phi, int a,
               Eigen::VectorXd& phi_next) const override;
  bool lastUpdateFinite() const override { return error_.allFinite(); }
  const Eigen::MatrixXd& learned(int a) const { return f_[static_cast<size_t>(a)]; }

  Json save() const override;
  void load(const Json& j) override;

 protected:
  void computeTransition(int a, Eigen::MatrixXd& f) override { f = f_[static_cast<size_t>(a)]; }

 private:
  std::vector<Eigen::MatrixXd> f_;
  Eigen::VectorXd error_;
};

// MixFS (eqs. 5.7-5.8): f_a(phi(x), x) = dF_a phi(x) + phi(x + A_a x + B_a phi(x) + d_a), all
// parameters from zero (so it starts by predicting that nothing moves), learned by algorithm 4.
class MixFSDynamics final : public FeatureDynamics {
 public:
  struct Parameters {
    Eigen::MatrixXd dF;  // K x K
    Eigen::MatrixXd A;   // D x D
    Eigen::MatrixXd B;   // D x K
    Eigen::VectorXd d;   // D
  };

  // `bfs` is phi, and its centers mu_i are eq. 5.6's representative states; it must outlive
  // the model.
  MixFSDynamics(const bf::NGnet& bfs, int action_count, bool constrain);

  bool usesState() const override { return true; }
  void update(const Eigen::VectorXd& x, const Eigen::VectorXd& phi, int a,
              const Eigen::VectorXd& x_next, const Eigen::VectorXd& phi_next,
              double alpha) override;
  void predict(const Eigen::VectorXd& x, const Eigen::VectorXd& phi, int a,
               Eigen::VectorXd& phi_next) const override;

  bool lastUpdateFinite() const override {
    return x_error_.allFinite() && phi_error_.allFinite();
  }
  Eigen::Index stateSize() const { return bfs_.dimension(); }
  const Parameters& parameters(int a) const { return p_[static_cast<size_t>(a)]; }
  // Section 5.4.1's reuse: A_a and d_a from a model learned elsewhere; dF_a and B_a, which
  // belong to that task's BFs, start from zero. Throws std::invalid_argument on other sizes.
  void reuse(const std::vector<Eigen::MatrixXd>& A, const std::vector<Eigen::VectorXd>& d);

  Json save() const override;
  void load(const Json& j) override;

 protected:
  void computeTransition(int a, Eigen::MatrixXd& f) override;

 private:
  void checkState(const Eigen::VectorXd& x, const char* what) const;
  // Eq. 5.7 with parameters p into phi_next; x~' is left in x_pred_.
  void predictInto(const Parameters& p, const Eigen::VectorXd& x, const Eigen::VectorXd& phi,
                   Eigen::VectorXd& phi_next) const;

  const bf::NGnet& bfs_;
  std::vector<Parameters> p_;
  // Scratch for update() and predict(); one thread per model.
  mutable Eigen::VectorXd x_pred_, phi_pred_;
  Eigen::VectorXd x_error_, phi_error_;
};

}  // namespace skygraph::model
