#include "engine/run/checkpoint.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>

namespace skygraph {

std::uint64_t fnv1a64(std::string_view data) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : data) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

namespace {

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

// A whole number >= 0 that fits `max`; nlohmann keeps non-negative integers as unsigned.
bool isCount(const Json& j, std::uint64_t max) {
  return j.is_number_unsigned() && j.get<std::uint64_t>() <= max;
}

// The text the checksum covers. A string that is not UTF-8 (a graph folder's path) is written
// with U+FFFD in its place, as nlohmann would otherwise throw.
std::string canonical(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace

// The checksum covers the file's exact bytes but its own field, which closes the object:
// {...content...,"checksum":"0123456789abcdef"}. Any changed byte is found, even one that
// leaves the same numbers after parsing.
constexpr std::string_view kChecksumKey = ",\"checksum\":\"";

std::string sealCheckpoint(Json checkpoint) {
  checkpoint.erase("checksum");
  std::string text = canonical(checkpoint);
  if (text.size() < 2 || text.back() != '}') return text;  // not an object: refused on reading
  const std::string sum = hex(fnv1a64(text));
  text.pop_back();
  return text + std::string(kChecksumKey) + sum + "\"}";
}

std::string openCheckpoint(const std::string& text, Json& checkpoint) {
  Json ck = Json::parse(text, nullptr, false);
  if (ck.is_discarded()) return "it is not valid JSON (torn or edited)";
  if (!ck.is_object()) return "it is not a JSON object";
  const size_t tail = kChecksumKey.size() + 16 + 2;
  const size_t at = text.size() >= tail ? text.size() - tail : std::string::npos;
  if (at == std::string::npos || text.compare(at, kChecksumKey.size(), kChecksumKey) != 0 ||
      text.compare(text.size() - 2, 2, "\"}") != 0)
    return "it has no \"checksum\" at its end (not written by this version, or edited)";
  const std::string stored = text.substr(at + kChecksumKey.size(), 16);
  const std::string actual = hex(fnv1a64(text.substr(0, at) + "}"));
  if (stored != actual)
    return "its checksum does not match its content (stored " + stored + ", content " + actual +
           "): the file was damaged or edited";
  ck.erase("checksum");
  constexpr auto kMaxLong = static_cast<std::uint64_t>(std::numeric_limits<long>::max());
  const struct {
    const char* name;
    bool ok;
    const char* want;
  } fields[] = {
      {"skygraph_checkpoint", ck.contains("skygraph_checkpoint") && ck["skygraph_checkpoint"] == 1,
       "the number 1"},
      {"episodes_done", ck.contains("episodes_done") && isCount(ck["episodes_done"], kMaxLong),
       "a whole number >= 0"},
      {"seed", ck.contains("seed") && ck["seed"].is_number_unsigned(), "a whole number >= 0"},
      {"wall_time",
       ck.contains("wall_time") && ck["wall_time"].is_number() &&
           std::isfinite(ck["wall_time"].get<double>()) && ck["wall_time"].get<double>() >= 0,
       "a number of seconds >= 0"},
      {"csv_bytes", ck.contains("csv_bytes") && isCount(ck["csv_bytes"], kMaxLong),
       "a whole number of bytes >= 0"},
      {"events_bytes", ck.contains("events_bytes") && isCount(ck["events_bytes"], kMaxLong),
       "a whole number of bytes >= 0"},
      {"structure",
       ck.contains("structure") && ck["structure"].is_object() &&
           ck["structure"].contains("nodes") && ck["structure"]["nodes"].is_array() &&
           ck["structure"].contains("links") && ck["structure"]["links"].is_array(),
       "an object with the arrays \"nodes\" and \"links\""},
      {"modules", ck.contains("modules") && ck["modules"].is_object(), "an object"},
  };
  for (const auto& f : fields)
    if (!f.ok)
      return std::string("\"") + f.name + "\" " +
             (ck.contains(f.name) ? "is not " : "is missing; it must be ") + f.want;
  checkpoint = std::move(ck);
  return {};
}

}  // namespace skygraph
