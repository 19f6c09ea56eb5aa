#include "engine/core/param.h"

#include "engine/core/module.h"

namespace skygraph {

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
