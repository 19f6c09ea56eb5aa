#include "engine/core/types.h"

#include <algorithm>

namespace skygraph {

TypeRegistry& TypeRegistry::instance() {
  static TypeRegistry r;
  return r;
}

void TypeRegistry::add(TypeId t) {
  if (std::find(types_.begin(), types_.end(), t) == types_.end()) types_.push_back(t);
}

TypeId TypeRegistry::find(const std::string& name) const {
  for (TypeId t : types_)
    if (t->name == name) return t;
  return nullptr;
}

}  // namespace skygraph
