// Named, typed, documented module parameters, declared as members of the module:
//   Param<double> alpha{this, "alpha", 0.3, "Step size of the update.", {.min = 0, .max = 1}};
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/core/json_value.h"
#include "engine/core/types.h"

namespace skygraph {

class Module;

// A matrix default written as rows: matrixOf({{0.1, 0.5}}).
Eigen::MatrixXd matrixOf(std::initializer_list<std::initializer_list<double>> rows);

struct ParamLimits {
  std::optional<double> min;  // numbers, and each element of vectors and matrices
  std::optional<double> max;
  std::string unit;
  std::vector<std::string> choices;  // strings only: the allowed values
  bool required = false;             // no default: a graph file must give it
  bool run_output = false;           // strings: a file the module writes in the run directory
};

// Why `name` cannot be a module's output file in a run directory (absolute, climbing out with
// "..", or one of the run's own files), or nothing. Checked when the parameter is set, so a
// graph file is refused at load, and again when the file is written.
std::optional<std::string> runOutputProblem(const std::string& name);

// What the registry, the canvas and `skygraph-run nodes` know of a parameter.
struct ParamSpec {
  std::string name;
  TypeId type = nullptr;
  Json default_value;  // null when required
  ParamLimits limits;
  std::string help;
};

class ParamBase {
 public:
  ParamBase(Module* owner, TypeId type, std::string name, std::string help, ParamLimits limits);
  virtual ~ParamBase() = default;
  ParamBase(const ParamBase&) = delete;
  ParamBase& operator=(const ParamBase&) = delete;

  const ParamSpec& spec() const { return spec_; }
  const std::string& name() const { return spec_.name; }
  bool isSet() const { return set_; }

  // Checks type and range; on failure leaves the value as it was and returns why.
  std::optional<std::string> set(const Json& value);
  virtual Json value() const = 0;

 protected:
  virtual std::optional<std::string> assign(const Json& value) = 0;
  std::optional<std::string> checkRange(double v) const;
  ParamSpec spec_;

 private:
  bool set_ = false;
};

template <class T>
class Param final : public ParamBase {
 public:
  Param(Module* owner, std::string name, T default_value, std::string help, ParamLimits limits = {})
      : ParamBase(owner, typeOf<T>(), std::move(name), std::move(help), std::move(limits)),
        value_(std::move(default_value)) {
    if (!spec_.limits.required) spec_.default_value = toValueJson(value_);
  }

  const T& operator()() const { return value_; }
  const T& get() const { return value_; }
  Json value() const override { return toValueJson(value_); }

 private:
  static Json toValueJson(const T& v) {
    if constexpr (std::is_same_v<T, Eigen::VectorXd> || std::is_same_v<T, Eigen::MatrixXd>)
      return toJson(v);
    else
      return Json(v);
  }

  std::optional<std::string> assign(const Json& j) override {
    T v{};
    if (auto err = fromJson(j, v)) return err;
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (auto err = checkRange(static_cast<double>(v))) return err;
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (spec_.limits.run_output && !v.empty())
        if (auto err = runOutputProblem(v)) return err;
      if (!spec_.limits.choices.empty()) {
        bool ok = false;
        for (const auto& c : spec_.limits.choices) ok = ok || c == v;
        if (!ok) return "\"" + v + "\" is not one of " + choicesText();
      }
    } else if constexpr (std::is_same_v<T, Eigen::VectorXd> || std::is_same_v<T, Eigen::MatrixXd>) {
      for (Eigen::Index i = 0; i < v.size(); ++i)
        if (auto err = checkRange(v.data()[i])) return "element " + std::to_string(i) + ": " + *err;
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      for (size_t i = 0; i < v.size(); ++i)
        if (auto err = checkRange(v[i])) return "element " + std::to_string(i) + ": " + *err;
    }
    value_ = std::move(v);
    return std::nullopt;
  }

  std::string choicesText() const {
    std::string s;
    for (const auto& c : spec_.limits.choices) s += (s.empty() ? "" : ", ") + ("\"" + c + "\"");
    return s;
  }

  T value_;
};

}  // namespace skygraph
