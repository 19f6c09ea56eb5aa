// Graph files written by tests and benchmarks, as text.
#pragma once

#include <string>

namespace skygraph::test {

// A loop and `n` counters, each ticked by the loop's control step: a wide graph for loader
// tests and the loading benchmark.
inline std::string wideGraph(int n) {
  std::string text = "{\"skygraph\": 1, \"nodes\": [{\"id\": \"loop\", \"type\": \"EpisodeLoop\"}";
  for (int i = 0; i < n; ++i)
    text += ",\n{\"id\": \"c" + std::to_string(i) + "\", \"type\": \"Counter\"}";
  text += "], \"links\": [";
  for (int i = 0; i < n; ++i)
    text += std::string(i ? ",\n" : "") + "{\"from\": \"loop.control_step\", \"to\": \"c" +
            std::to_string(i) + ".tick\"}";
  return text + "]}";
}

}  // namespace skygraph::test
