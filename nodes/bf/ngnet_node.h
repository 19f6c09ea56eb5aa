#pragma once

#include <memory>

#include "engine/core/module.h"
#include "engine/core/registry.h"
#include "nodes/bf/ngnet.h"

SKYGRAPH_TYPE(skygraph::bf::NGnet, "ngnet",
              "A set of normalized Gaussian basis functions (centers and covariances, eq. 2.4).");

namespace skygraph {

// NGnet basis functions with grid allocation (sections 2.2.1 and 2.3.1) as a node.
class NGnetNode final : public Module {
 public:
  static NodeInfo info() {
    return {"NGnet", "bf",
            "Normalized Gaussian network (eq. 2.4): `features` is phi(x) of the `state` it reads, "
            "and `bfs` the basis functions themselves for DCOB and WF-DCOB. The BFs sit on a grid "
            "from `min` to `max` with `counts` points per dimension, their covariance from the "
            "spacing (or Sigma^-1 = diag(inverse_variance)), optionally jittered by uniform noise "
            "drawn from the node's random stream. Defaults: Maze2D's 8x8 set over [-1.1,1.1]^2 "
            "with SkyAI's noise. allocation \"spring_damper\" spreads `count` BFs over the box "
            "from `min` to `max` instead (appendix A, algorithm 6); \"file\" reads a BF file "
            "(`bf_file`) that an earlier run saved with `save_bfs`."};
  }

  Param<std::string> allocation{this, "allocation", "grid",
                                "\"grid\" (section 2.3.1), \"spring_damper\" (section 2.3.2) or "
                                "\"file\" (BFs saved by an earlier allocation).",
                                {.choices = {"grid", "spring_damper", "file"}}};
  Param<int> count{this, "count", 0, "K, the number of BFs of the spring-damper allocation.",
                   {.min = 0}};
  Param<double> sigma_factor{this, "sigma_factor", 0.6,
                             "F_Sigma of eq. A.2: Sigma = (F_Sigma r)^2 I.", {.min = 1e-9}};
  Param<std::string> bf_file{this, "bf_file", "",
                             "With allocation \"file\": the BF file, relative to the graph "
                             "file's folder."};
  Param<std::string> save_bfs{this, "save_bfs", "",
                              "If set, the allocated BFs are written to this file in the run "
                              "directory, for `bf_file` of a later run.", {.run_output = true}};
  Param<Eigen::VectorXd> min{this, "min", Eigen::Vector2d(-1.1, -1.1), "Grid start per dimension."};
  Param<Eigen::VectorXd> max{this, "max", Eigen::Vector2d(1.1, 1.1), "Grid end per dimension."};
  Param<Eigen::VectorXd> counts{this, "counts", Eigen::Vector2d(8, 8),
                                "Grid points per dimension (whole numbers >= 1).", {.min = 1}};
  Param<double> width_factor{this, "width_factor", 0.75,
                             "Standard deviation = width_factor * spacing / 2 (SkyAI's rule), "
                             "unless inverse_variance is given.",
                             {.min = 1e-6}};
  Param<Eigen::VectorXd> inverse_variance{this, "inverse_variance", Eigen::Vector2d(100, 100),
                                          "Diagonal of Sigma^-1 for every BF; empty: from the "
                                          "spacing.",
                                          {.min = 0}};
  Param<double> noise_center{this, "noise_center", 0.05,
                             "Half-width of uniform noise on each center coordinate.", {.min = 0}};
  Param<double> noise_inverse_variance{this, "noise_inverse_variance", 50.0,
                                       "Half-width of uniform noise on Sigma^-1's diagonal.",
                                       {.min = 0}};
  Param<double> noise_inverse_covariance{this, "noise_inverse_covariance", 45.0,
                                         "Half-width of uniform noise on Sigma^-1's off-diagonal.",
                                         {.min = 0}};

  InPort<Eigen::VectorXd> state{this, "state", "The state x whose features are wanted."};
  OutPort<Eigen::VectorXd> features{this, "features", &NGnetNode::computeFeatures,
                                    "phi(x) of eq. 2.4, one value per BF, summing to 1."};
  OutPort<bf::NGnet> bfs{this, "bfs", &NGnetNode::network, "The basis functions."};
  OutPort<int> size{this, "size", &size_, "Number of BFs."};

  std::vector<ConfigProblem> configure() override;
  void reset() override;
  void saveState(Json& s) const override;
  void loadState(const Json& s) override;

 private:
  const Eigen::VectorXd& computeFeatures();
  const bf::NGnet& network();
  bf::GridSpec spec() const;
  std::vector<bf::Gaussian> allocate();

  std::vector<bf::Gaussian> from_file_;  // allocation "file": read once, in configure()
  std::string from_file_state_;          // its "state": what the BFs were allocated over
  std::unique_ptr<bf::NGnet> net_;
  int size_ = 0;
  // phi is recomputed only when the state changed since the last pull.
  Eigen::VectorXd last_x_;
  Eigen::VectorXd phi_;
};

}  // namespace skygraph
