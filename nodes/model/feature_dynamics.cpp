#include "nodes/model/feature_dynamics.h"

#include <stdexcept>
#include <string>

namespace skygraph::model {

namespace {

void need(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

// A list of matrices (or vectors) of one shape from a checkpoint or model file.
template <class M>
std::vector<M> readList(const Json& j, const char* key, size_t count, Eigen::Index rows,
                        Eigen::Index cols) {
  need(j.contains(key) && j.at(key).is_array() && j.at(key).size() == count,
       std::string("\"") + key + "\" must list " + std::to_string(count) + " per-action values");
  std::vector<M> out(count);
  for (size_t a = 0; a < count; ++a) {
    if (auto e = fromJson(j.at(key).at(a), out[a]))
      throw std::invalid_argument(std::string("\"") + key + "\" of action " + std::to_string(a) +
                                  ": " + *e);
    need(out[a].rows() == rows && out[a].cols() == cols,
         std::string("\"") + key + "\" of action " + std::to_string(a) + " is " +
             std::to_string(out[a].rows()) + "x" + std::to_string(out[a].cols()) + ", not " +
             std::to_string(rows) + "x" + std::to_string(cols));
  }
  return out;
}

}  // namespace

FeatureDynamics::FeatureDynamics(Eigen::Index feature_size, int action_count, bool constrain)
    : feature_size_(feature_size), action_count_(action_count), constrain_(constrain) {
  need(feature_size >= 1, "a dynamics model needs at least one feature");
  need(action_count >= 1, "a dynamics model needs at least one action");
  planning_.assign(static_cast<size_t>(action_count),
                   Eigen::MatrixXd::Zero(feature_size, feature_size));
  fresh_.assign(static_cast<size_t>(action_count), false);
}

const Eigen::MatrixXd& FeatureDynamics::transitionMatrix(int a) {
  checkAction(a);
  Eigen::MatrixXd& f = planning_[static_cast<size_t>(a)];
  if (!fresh_[static_cast<size_t>(a)]) {
    computeTransition(a, f);
    if (constrain_) constrainTransition(f);
    fresh_[static_cast<size_t>(a)] = true;
    ++extractions_;
  }
  return f;
}

// The checks on the hot path build their messages only when they fail.
void FeatureDynamics::checkAction(int a) const {
  if (a < 0 || a >= action_count_)
    throw std::invalid_argument("action " + std::to_string(a) + " is not one of the model's " +
                                std::to_string(action_count_));
}

void FeatureDynamics::checkFeatures(const Eigen::VectorXd& phi, const char* what) const {
  if (phi.size() != feature_size_)
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(phi.size()) +
                                " features; the model has " + std::to_string(feature_size_));
}

void FeatureDynamics::markAllChanged() { fresh_.assign(fresh_.size(), false); }

void constrainTransition(Eigen::MatrixXd& f) {
  f = f.cwiseMax(0.0).cwiseMin(1.0);
  for (Eigen::Index i = 0; i < f.cols(); ++i) {
    const double sum = f.col(i).sum();
    if (sum > 1.0) f.col(i) /= sum;
  }
}

// --- Simple -------------------------------------------------------------------------------

SimpleDynamics::SimpleDynamics(Eigen::Index feature_size, int action_count, bool constrain)
    : FeatureDynamics(feature_size, action_count, constrain),
      f_(static_cast<size_t>(action_count), Eigen::MatrixXd::Zero(feature_size, feature_size)),
      error_(feature_size) {}

void SimpleDynamics::update(const Eigen::VectorXd&, const Eigen::VectorXd& phi, int a,
                            const Eigen::VectorXd&, const Eigen::VectorXd& phi_next,
                            double alpha) {
  checkAction(a);
  checkFeatures(phi, "phi");
  checkFeatures(phi_next, "phi'");
  Eigen::MatrixXd& f = f_[static_cast<size_t>(a)];
  // Written so that Eigen needs no temporaries (this runs at every action).
  error_ = phi_next;
  error_.noalias() -= f * phi;
  error_ *= alpha;
  f.noalias() += error_ * phi.transpose();
  // Eq. 5.1's F_a is the planning matrix itself, so section 5.3.3's constraint keeps the learned
  // one in range (as SkyAI's Simple model did), not only a copy.
  if (constrained()) constrainTransition(f);
  markChanged(a);
}

void SimpleDynamics::predict(const Eigen::VectorXd&, const Eigen::VectorXd& phi, int a,
                             Eigen::VectorXd& phi_next) const {
  checkAction(a);
  checkFeatures(phi, "phi");
  phi_next.noalias() = f_[static_cast<size_t>(a)] * phi;
}

Json SimpleDynamics::save() const {
  Json list = Json::array();
  for (const Eigen::MatrixXd& f : f_) list.push_back(toJson(f));
  return {{"F", list}};
}

void SimpleDynamics::load(const Json& j) {
  f_ = readList<Eigen::MatrixXd>(j, "F", f_.size(), featureSize(), featureSize());
  markAllChanged();
}

// --- MixFS --------------------------------------------------------------------------------

MixFSDynamics::MixFSDynamics(const bf::NGnet& bfs, int action_count, bool constrain)
    : FeatureDynamics(bfs.size(), action_count, constrain), bfs_(bfs) {
  const Eigen::Index k = bfs.size(), d = bfs.dimension();
  Parameters zero{Eigen::MatrixXd::Zero(k, k), Eigen::MatrixXd::Zero(d, d),
                  Eigen::MatrixXd::Zero(d, k), Eigen::VectorXd::Zero(d)};
  p_.assign(static_cast<size_t>(action_count), zero);
  x_pred_.resize(d);
  x_error_.resize(d);
  phi_pred_.resize(k);
  phi_error_.resize(k);
}

void MixFSDynamics::checkState(const Eigen::VectorXd& x, const char* what) const {
  if (x.size() != stateSize())
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(x.size()) +
                                " elements; the model's state has " + std::to_string(stateSize()));
}

void MixFSDynamics::update(const Eigen::VectorXd& x, const Eigen::VectorXd& phi, int a,
                           const Eigen::VectorXd& x_next, const Eigen::VectorXd& phi_next,
                           double alpha) {
  checkAction(a);
  checkState(x, "x");
  checkState(x_next, "x'");
  checkFeatures(phi, "phi");
  checkFeatures(phi_next, "phi'");
  Parameters& p = p_[static_cast<size_t>(a)];
  // Algorithm 4, lines 1-2: the predictions with the parameters before this update.
  predictInto(p, x, phi, phi_pred_);
  // Lines 3-5: the state-space model towards x'.
  x_error_.noalias() = alpha * (x_next - x_pred_);
  p.A.noalias() += x_error_ * x.transpose();
  p.B.noalias() += x_error_ * phi.transpose();
  p.d += x_error_;
  // Line 6: the feature-space correction towards phi(x').
  phi_error_.noalias() = alpha * (phi_next - phi_pred_);
  p.dF.noalias() += phi_error_ * phi.transpose();
  markChanged(a);
}

void MixFSDynamics::predict(const Eigen::VectorXd& x, const Eigen::VectorXd& phi, int a,
                            Eigen::VectorXd& phi_next) const {
  checkAction(a);
  checkState(x, "x");
  checkFeatures(phi, "phi");
  predictInto(p_[static_cast<size_t>(a)], x, phi, phi_next);
}

void MixFSDynamics::predictInto(const Parameters& p, const Eigen::VectorXd& x,
                                const Eigen::VectorXd& phi, Eigen::VectorXd& phi_next) const {
  // x~' = x + A x + B phi + d (eq. 5.8), then eq. 5.7; written so that Eigen needs no
  // temporaries (this runs at every action).
  x_pred_ = x;
  x_pred_.noalias() += p.A * x;
  x_pred_.noalias() += p.B * phi;
  x_pred_ += p.d;
  bfs_.features(x_pred_, phi_next);
  phi_next.noalias() += p.dF * phi;
}

void MixFSDynamics::computeTransition(int a, Eigen::MatrixXd& f) {
  // Eq. 5.6: column i is f_a(e_i, mu_i) = dF_a e_i + phi(mu_i + A_a mu_i + B_a e_i + d_a).
  const Parameters& p = p_[static_cast<size_t>(a)];
  for (Eigen::Index i = 0; i < featureSize(); ++i) {
    const Eigen::VectorXd& mu = bfs_.bfs()[static_cast<size_t>(i)].mu;
    x_pred_ = mu;
    x_pred_.noalias() += p.A * mu;
    x_pred_ += p.B.col(i);
    x_pred_ += p.d;
    bfs_.features(x_pred_, phi_pred_);
    f.col(i) = phi_pred_ + p.dF.col(i);
  }
}

void MixFSDynamics::reuse(const std::vector<Eigen::MatrixXd>& A,
                          const std::vector<Eigen::VectorXd>& d) {
  need(A.size() == p_.size() && d.size() == p_.size(),
       "the reused model has " + std::to_string(A.size()) + " actions; this one has " +
           std::to_string(p_.size()));
  for (size_t a = 0; a < p_.size(); ++a) {
    need(A[a].rows() == stateSize() && A[a].cols() == stateSize() && d[a].size() == stateSize(),
         "the reused model's state has " + std::to_string(d[a].size()) +
             " dimensions; this one's has " + std::to_string(stateSize()));
    p_[a].A = A[a];
    p_[a].d = d[a];
    p_[a].dF.setZero();
    p_[a].B.setZero();
  }
  markAllChanged();
}

Json MixFSDynamics::save() const {
  Json dF = Json::array(), A = Json::array(), B = Json::array(), d = Json::array();
  for (const Parameters& p : p_) {
    dF.push_back(toJson(p.dF));
    A.push_back(toJson(p.A));
    B.push_back(toJson(p.B));
    d.push_back(toJson(p.d));
  }
  return {{"dF", dF}, {"A", A}, {"B", B}, {"d", d}};
}

void MixFSDynamics::load(const Json& j) {
  const size_t n = p_.size();
  const Eigen::Index k = featureSize(), s = stateSize();
  auto dF = readList<Eigen::MatrixXd>(j, "dF", n, k, k);
  auto A = readList<Eigen::MatrixXd>(j, "A", n, s, s);
  auto B = readList<Eigen::MatrixXd>(j, "B", n, s, k);
  auto d = readList<Eigen::VectorXd>(j, "d", n, s, 1);
  for (size_t a = 0; a < n; ++a) p_[a] = {dF[a], A[a], B[a], d[a]};
  markAllChanged();
}

}  // namespace skygraph::model
