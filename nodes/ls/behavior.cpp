#include "nodes/ls/behavior.h"

namespace skygraph::ls {

std::string_view strategyName(Strategy s) {
  switch (s) {
    case Strategy::scratch: return "scratch";
    case Strategy::accelerating: return "accelerating";
    case Strategy::freeing: return "freeing";
    case Strategy::planning: return "planning";
  }
  return "?";
}

char strategyLetter(Strategy s) {
  switch (s) {
    case Strategy::scratch: return 'S';
    case Strategy::accelerating: return 'A';
    case Strategy::freeing: return 'F';
    case Strategy::planning: return 'P';
  }
  return '?';
}

}  // namespace skygraph::ls
