#include "engine/core/param.h"

#include <charconv>

#include "engine/core/module.h"

namespace skygraph {
namespace {

// Shortest form that reads back exactly: 1 rather than 1.0, 1e-09 rather than 1.0000000000000001e-09.
std::string numberText(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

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
  std::string range;
  if (l.min && l.max)
    range = "in [" + numberText(*l.min) + ", " + numberText(*l.max) + "]";
  else if (l.min)
    range = ">= " + numberText(*l.min);
  else
    range = "<= " + numberText(*l.max);
  return numberText(v) + " is out of range: must be " + range;
}

}  // namespace skygraph
