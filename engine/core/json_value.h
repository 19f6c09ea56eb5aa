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

// The shortest text that reads back as v: "1" rather than "1.0", for messages and listings.
std::string formatNumber(double v);

// A range as people read it: "in [0, 1]", ">= 1", "<= 5", or "" when unbounded.
std::string formatRange(const std::optional<double>& min, const std::optional<double>& max);

// "a string", "an object", ...: for messages.
std::string describeJson(const Json& j);

}  // namespace skygraph
