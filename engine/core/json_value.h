// Conversions between JSON and the engine's value types, shared by parameters and checkpoints.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace skygraph {

using Json = nlohmann::json;

Json toJson(const Eigen::VectorXd& v);
Json toJson(const Eigen::MatrixXd& m);

// Each returns an error text ("expected a real number, got a string") or nothing on success.
std::optional<std::string> fromJson(const Json& j, double& out);
std::optional<std::string> fromJson(const Json& j, int& out);
std::optional<std::string> fromJson(const Json& j, bool& out);
std::optional<std::string> fromJson(const Json& j, std::string& out);
std::optional<std::string> fromJson(const Json& j, Eigen::VectorXd& out);
std::optional<std::string> fromJson(const Json& j, Eigen::MatrixXd& out);
std::optional<std::string> fromJson(const Json& j, std::vector<double>& out);

// "a string", "an object", ...: for messages.
std::string describeJson(const Json& j);

}  // namespace skygraph
