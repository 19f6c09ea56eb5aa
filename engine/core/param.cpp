#include "engine/core/param.h"

#include "engine/core/module.h"

namespace skygraph {

Eigen::MatrixXd matrixOf(std::initializer_list<std::initializer_list<double>> rows) {
  const auto cols = rows.size() ? static_cast<Eigen::Index>(rows.begin()->size()) : 0;
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), cols);
  Eigen::Index r = 0;
  for (const auto& row : rows) {
    Eigen::Index c = 0;
    for (double v : row) m(r, c++) = v;
    ++r;
  }
  return m;
}

ParamBase::ParamBase(Module* owner, TypeId type, std::string name, std::string help,
                     ParamLimits limits) {
  spec_.name = std::move(name);
  spec_.type = type;
  spec_.help = std::move(help);
  spec_.limits = std::move(limits);
  owner->declareParam(this);
}

std::optional<std::string> ParamBase::set(const Json& value) {
  auto err = assign(value);
  if (!err) set_ = true;
  return err;
}

std::optional<std::string> ParamBase::checkRange(double v) const {
  const auto& l = spec_.limits;
  const bool low = l.min && v < *l.min;
  const bool high = l.max && v > *l.max;
  if (!low && !high) return std::nullopt;
  return formatNumber(v) + " is out of range: must be " + formatRange(l.min, l.max);
}

}  // namespace skygraph
