#include "engine/core/json_value.h"

#include <charconv>
#include <cmath>
#include <limits>

namespace skygraph {

Json toJson(const Eigen::VectorXd& v) {
  Json j = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

Json toJson(const Eigen::MatrixXd& m) {
  Json j = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    Json row = Json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    j.push_back(std::move(row));
  }
  return j;
}

std::string formatNumber(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string formatRange(const std::optional<double>& min, const std::optional<double>& max) {
  if (min && max) return "in [" + formatNumber(*min) + ", " + formatNumber(*max) + "]";
  if (min) return ">= " + formatNumber(*min);
  if (max) return "<= " + formatNumber(*max);
  return "";
}

std::string describeJson(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::object: return "an object";
    case Json::value_t::array: return "a list";
    case Json::value_t::string: return "the string \"" + j.get<std::string>() + "\"";
    case Json::value_t::boolean: return j.get<bool>() ? "true" : "false";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "the number " + j.dump();
    default: return "an unsupported value";
  }
}

std::optional<std::string> fromJson(const Json& j, double& out) {
  if (!j.is_number()) return "expected a real number, got " + describeJson(j);
  const double v = j.get<double>();
  if (!std::isfinite(v)) return "expected a finite real number";
  out = v;
  return std::nullopt;
}

std::optional<std::string> fromJson(const Json& j, int& out) {
  if (j.is_number_float()) {
    const double v = j.get<double>();
    if (v != std::floor(v)) return "expected an integer, got " + describeJson(j);
    if (std::fabs(v) > std::numeric_limits<int>::max()) return j.dump() + " is too large for an integer";
    out = static_cast<int>(v);
    return std::nullopt;
  }
  if (j.is_number_unsigned()) {
    if (j.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
      return j.dump() + " is too large for an integer (at most 2147483647)";
    out = static_cast<int>(j.get<std::uint64_t>());
    return std::nullopt;
  }
  if (!j.is_number_integer()) return "expected an integer, got " + describeJson(j);
  const auto v = j.get<std::int64_t>();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    return j.dump() + " is too large for an integer (-2147483648 to 2147483647)";
  out = static_cast<int>(v);
  return std::nullopt;
}

std::optional<std::string> fromJson(const Json& j, bool& out) {
  if (!j.is_boolean()) return "expected true or false, got " + describeJson(j);
  out = j.get<bool>();
  return std::nullopt;
}

std::optional<std::string> fromJson(const Json& j, std::string& out) {
  if (!j.is_string()) return "expected a string, got " + describeJson(j);
  out = j.get<std::string>();
  return std::nullopt;
}

std::optional<std::string> fromJson(const Json& j, std::vector<double>& out) {
  if (!j.is_array()) return "expected a list of real numbers, got " + describeJson(j);
  std::vector<double> v;
  v.reserve(j.size());
  for (const auto& e : j) {
    double x = 0;
    if (auto err = fromJson(e, x)) return "in list element " + std::to_string(v.size()) + ": " + *err;
    v.push_back(x);
  }
  out = std::move(v);
  return std::nullopt;
}

std::optional<std::string> fromJson(const Json& j, Eigen::VectorXd& out) {
  std::vector<double> v;
  if (auto err = fromJson(j, v)) return err;
  out = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  return std::nullopt;
}

std::optional<std::string> fromJson(const Json& j, Eigen::MatrixXd& out) {
  if (!j.is_array()) return "expected a matrix as a list of rows, got " + describeJson(j);
  std::vector<std::vector<double>> rows;
  for (const auto& r : j) {
    std::vector<double> row;
    if (auto err = fromJson(r, row)) return "in matrix row " + std::to_string(rows.size()) + ": " + *err;
    if (!rows.empty() && row.size() != rows.front().size())
      return "matrix row " + std::to_string(rows.size()) + " has " + std::to_string(row.size()) +
             " columns, row 0 has " + std::to_string(rows.front().size());
    rows.push_back(std::move(row));
  }
  const auto nr = static_cast<Eigen::Index>(rows.size());
  const auto nc = static_cast<Eigen::Index>(rows.empty() ? 0 : rows.front().size());
  Eigen::MatrixXd m(nr, nc);
  for (Eigen::Index r = 0; r < nr; ++r)
    for (Eigen::Index c = 0; c < nc; ++c) m(r, c) = rows[static_cast<size_t>(r)][static_cast<size_t>(c)];
  out = std::move(m);
  return std::nullopt;
}

}  // namespace skygraph
