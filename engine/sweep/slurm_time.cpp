#include "engine/sweep/slurm_time.h"

#include <cctype>
#include <cstdio>
#include <vector>

namespace skygraph {

namespace {

// Whole numbers of 1 to 7 digits separated by ':'; false for anything else.
bool fields(const std::string& text, std::vector<long>& out) {
  out.assign(1, 0);
  size_t digits = 0;
  for (char c : text) {
    if (c == ':') {
      if (digits == 0) return false;
      out.push_back(0);
      digits = 0;
    } else if (std::isdigit(static_cast<unsigned char>(c)) && ++digits <= 7) {
      out.back() = out.back() * 10 + (c - '0');
    } else {
      return false;
    }
  }
  return digits > 0;
}

}  // namespace

bool parseSlurmTime(const std::string& text, long& seconds) {
  const size_t dash = text.find('-');
  std::vector<long> f;
  long total = 0;
  if (dash == std::string::npos) {
    // M, M:S, H:M:S
    if (!fields(text, f) || f.size() > 3) return false;
    if (f.size() == 1) total = f[0] * 60;
    if (f.size() == 2) total = f[1] < 60 ? f[0] * 60 + f[1] : -1;
    if (f.size() == 3) total = f[1] < 60 && f[2] < 60 ? f[0] * 3600 + f[1] * 60 + f[2] : -1;
  } else {
    // D-H, D-H:M, D-H:M:S
    std::vector<long> days;
    if (!fields(text.substr(0, dash), days) || days.size() != 1 ||
        !fields(text.substr(dash + 1), f) || f.size() > 3 || f[0] >= 24)
      return false;
    for (size_t i = 1; i < f.size(); ++i)
      if (f[i] >= 60) return false;
    total =
        days[0] * 86400 + f[0] * 3600 + (f.size() > 1 ? f[1] * 60 : 0) + (f.size() > 2 ? f[2] : 0);
  }
  if (total <= 0 || total > kMaxSlurmRunSeconds) return false;
  seconds = total;
  return true;
}

std::string formatSlurmTime(long seconds) {
  char text[48];
  const long days = seconds / 86400, rest = seconds % 86400;
  if (days > 0)
    std::snprintf(text, sizeof text, "%ld-%02ld:%02ld:%02ld", days, rest / 3600, rest / 60 % 60,
                  rest % 60);
  else
    std::snprintf(text, sizeof text, "%02ld:%02ld:%02ld", rest / 3600, rest / 60 % 60, rest % 60);
  return text;
}

}  // namespace skygraph
