#include "engine/core/cancel_check.h"

#include <utility>

namespace skygraph {
namespace {

thread_local std::function<bool()> current_check;

}  // namespace

void setCancelCheck(std::function<bool()> check) { current_check = std::move(check); }

bool cancelRequested() { return current_check && current_check(); }

}  // namespace skygraph
