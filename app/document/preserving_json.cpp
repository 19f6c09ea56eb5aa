#include "app/document/preserving_json.h"

#include <algorithm>
#include <array>
#include <set>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace skygraph::app {
namespace {

// Where a value sits in a graph decides the order of its keys when it is written anew.
enum class Role { Plain, Graph, Composites, Params, Param, Nodes, Node, Links, Link };

Role memberRole(Role parent, const std::string& key) {
  switch (parent) {
    case Role::Graph:
      if (key == "composites") return Role::Composites;
      if (key == "params") return Role::Params;
      if (key == "nodes") return Role::Nodes;
      if (key == "links") return Role::Links;
      return Role::Plain;
    case Role::Composites:
      return Role::Graph;  // an inline composite is a graph of its own
    case Role::Params:
      return Role::Param;
    default:
      return Role::Plain;
  }
}

Role elementRole(Role parent) {
  if (parent == Role::Nodes) return Role::Node;
  if (parent == Role::Links) return Role::Link;
  return Role::Plain;
}

// Keys a role lists come first, in its order; the others keep Json's alphabetical order.
size_t rank(Role role, const std::string& key) {
  static constexpr std::array<std::string_view, 9> graph = {
      "skygraph", "name", "description", "params", "run", "composites", "nodes", "links", "ui"};
  static constexpr std::array<std::string_view, 3> node = {"id", "type", "params"};
  static constexpr std::array<std::string_view, 2> link = {"from", "to"};
  static constexpr std::array<std::string_view, 2> param = {"value", "help"};
  auto find = [&](const auto& order) {
    return static_cast<size_t>(std::find(order.begin(), order.end(), key) - order.begin());
  };
  switch (role) {
    case Role::Graph:
      return find(graph);
    case Role::Node:
      return find(node);
    case Role::Link:
      return find(link);
    case Role::Param:
      return find(param);
    default:
      return 0;
  }
}

std::vector<std::string> orderedKeys(const Json& object, Role role) {
  std::vector<std::string> keys;
  for (const auto& item : object.items()) keys.push_back(item.key());
  std::stable_sort(keys.begin(), keys.end(), [role](const std::string& a, const std::string& b) {
    return rank(role, a) < rank(role, b);
  });
  return keys;
}

// How a value is laid out: on lines of its own at `indent`, or all on one line when `newline`
// is empty.
struct Place {
  std::string indent;
  std::string newline;
};

// A value placed after `lead` (the blanks before it in its container) follows that line.
Place placeAfter(std::string_view lead, const Place& outer) {
  const size_t nl = lead.rfind('\n');
  if (nl == std::string_view::npos) return {outer.indent, ""};
  const bool crlf = nl > 0 && lead[nl - 1] == '\r';
  return {std::string(lead.substr(nl + 1)), crlf ? "\r\n" : "\n"};
}

void writeFresh(std::string& out, const Json& v, Role role, const Place& at) {
  if (!v.is_structured() || v.empty()) {
    out += v.dump();
    return;
  }
  const bool object = v.is_object();
  const bool lines = !at.newline.empty();
  const Place inner{at.indent + "  ", at.newline};
  bool first = true;
  auto next = [&] {
    if (!first) out += ',';
    if (lines)
      out += at.newline + inner.indent;
    else if (!first)
      out += ' ';
    first = false;
  };
  out += object ? '{' : '[';
  if (object) {
    for (const std::string& key : orderedKeys(v, role)) {
      next();
      out += Json(key).dump();
      out += ": ";
      writeFresh(out, v.at(key), memberRole(role, key), inner);
    }
  } else {
    for (const Json& e : v) {
      next();
      writeFresh(out, e, elementRole(role), inner);
    }
  }
  if (lines) out += at.newline + at.indent;
  out += object ? '}' : ']';
}

// The original text, cut into values. Only whitespace lies between the pieces, as JSON allows
// nothing else there.
struct Item;
struct Node {
  std::string_view text;
  const Json* value = nullptr;  // null for a key that a later duplicate overrides
  std::vector<Item> items;      // members or elements, in the order written
};
struct Item {
  std::string_view lead;   // after '{', '[' or ','
  std::string_view key;    // as written, quotes and escapes included; empty in arrays
  std::string name;        // the key as read
  std::string_view colon;  // from the key to the value
  std::string_view post;   // after the value, before ',' or the closing bracket
  Node node;
};

struct Malformed {};

class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // Json::parse skips a byte order mark
  }

  size_t pos() const { return pos_; }

  std::string_view space() {
    const size_t begin = pos_;
    while (pos_ < text_.size() &&
           std::string_view(" \t\n\r").find(text_[pos_]) != std::string_view::npos)
      ++pos_;
    return text_.substr(begin, pos_ - begin);
  }

  Node value() {
    Node n;
    const size_t begin = pos_;
    const char c = peek();
    if (c == '{' || c == '[') {
      container(n, c == '{');
    } else if (c == '"') {
      string();
    } else {
      while (pos_ < text_.size() &&
             std::string_view(",]} \t\n\r").find(text_[pos_]) == std::string_view::npos)
        ++pos_;
      if (pos_ == begin) throw Malformed{};
    }
    n.text = text_.substr(begin, pos_ - begin);
    return n;
  }

 private:
  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }

  void expect(char c) {
    if (peek() != c) throw Malformed{};
    ++pos_;
  }

  void string() {
    expect('"');
    while (peek() != '"') {
      if (peek() == '\0') throw Malformed{};
      pos_ += peek() == '\\' ? 2 : 1;
    }
    ++pos_;
  }

  void container(Node& n, bool object) {
    const char close = object ? '}' : ']';
    ++pos_;
    std::string_view lead = space();
    if (peek() == close) {
      ++pos_;
      return;
    }
    for (;;) {
      Item item;
      item.lead = lead;
      if (object) {
        const size_t key = pos_;
        string();
        item.key = text_.substr(key, pos_ - key);
        item.name = Json::parse(item.key.begin(), item.key.end()).get<std::string>();
        const size_t colon = pos_;
        space();
        expect(':');
        space();
        item.colon = text_.substr(colon, pos_ - colon);
      }
      item.node = value();
      item.post = space();
      n.items.push_back(std::move(item));
      if (peek() != ',') break;
      ++pos_;
      lead = space();
    }
    expect(close);
  }

  std::string_view text_;
  size_t pos_ = 0;
};

// Gives every piece its value as Json read it, where the last of duplicate keys wins.
void attach(Node& n, const Json& parsed) {
  n.value = &parsed;
  if (parsed.is_object()) {
    std::set<std::string_view> seen;
    for (auto it = n.items.rbegin(); it != n.items.rend(); ++it)
      if (seen.insert(it->name).second) attach(it->node, parsed.at(it->name));
  } else if (parsed.is_array()) {
    for (size_t i = 0; i < n.items.size(); ++i) attach(n.items[i].node, parsed.at(i));
  }
}

bool sameKind(const Json& a, const Json& b) {
  return a.type() == b.type() || (a.is_number() && b.is_number());
}

const std::string* idOf(const Json& j) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find("id");
  return it != j.end() && it->is_string() ? &it->get_ref<const std::string&>() : nullptr;
}

class Writer {
 public:
  std::string out;

  void emit(const Node& n, const Json& v, Role role, const Place& at) {
    if (*n.value == v) {
      out += n.text;
    } else if (v.is_object() && n.value->is_object() && !n.items.empty()) {
      object(n, v, role, at);
    } else if (v.is_array() && n.value->is_array() && !n.items.empty()) {
      array(n, v, role, at);
    } else {
      writeFresh(out, v, role, at);
    }
  }

 private:
  struct Entry {
    std::string key;  // as it is to be written, empty in arrays
    std::string_view colon;
    const Node* source;  // what it was, or null when it is new
    const Json* value;
    Role role;
  };

  void object(const Node& n, const Json& v, Role role, const Place& at) {
    std::vector<Entry> entries;
    std::set<std::string_view> names;
    for (const Item& item : n.items) {
      names.insert(item.name);
      const auto found = v.find(item.name);
      if (item.node.value && found != v.end())
        entries.push_back(
            {std::string(item.key), item.colon, &item.node, &*found, memberRole(role, item.name)});
    }
    for (const std::string& key : orderedKeys(v, role))
      if (!names.count(key))
        entries.push_back({Json(key).dump(), ": ", nullptr, &v.at(key), memberRole(role, key)});
    join(n, entries, true, at);
  }

  // Elements are matched to the originals they most likely are: equal ones wherever they moved,
  // then nodes by id, then whatever stood at the same index.
  void array(const Node& n, const Json& v, Role role, const Place& at) {
    const std::vector<Item>& items = n.items;
    std::vector<const Node*> source(v.size(), nullptr);
    std::vector<bool> used(items.size(), false);
    auto take = [&](size_t j, size_t i) {
      source[j] = &items[i].node;
      used[i] = true;
    };
    for (size_t j = 0; j < v.size() && j < items.size(); ++j)
      if (*items[j].node.value == v[j]) take(j, j);
    std::unordered_multimap<size_t, size_t> byHash;
    for (size_t i = 0; i < items.size(); ++i)
      if (!used[i]) byHash.emplace(std::hash<Json>{}(*items[i].node.value), i);
    for (size_t j = 0; j < v.size(); ++j) {
      if (source[j]) continue;
      const auto [lo, hi] = byHash.equal_range(std::hash<Json>{}(v[j]));
      for (auto it = lo; it != hi; ++it)
        if (!used[it->second] && *items[it->second].node.value == v[j]) {
          take(j, it->second);
          break;
        }
    }
    for (size_t j = 0; j < v.size(); ++j) {
      const std::string* id = source[j] ? nullptr : idOf(v[j]);
      for (size_t i = 0; id && i < items.size(); ++i)
        if (!used[i] && idOf(*items[i].node.value) && *idOf(*items[i].node.value) == *id) {
          take(j, i);
          break;
        }
    }
    for (size_t j = 0; j < v.size() && j < items.size(); ++j)
      if (!source[j] && !used[j] && sameKind(*items[j].node.value, v[j])) take(j, j);

    std::vector<Entry> entries;
    for (size_t j = 0; j < v.size(); ++j)
      entries.push_back({"", "", source[j], &v[j], elementRole(role)});
    join(n, entries, false, at);
  }

  // Writes the entries with the blanks that stood at their positions in the original, so a
  // container keeps its layout whether items move, go or come.
  void join(const Node& n, const std::vector<Entry>& entries, bool object, const Place& at) {
    if (entries.empty()) {
      out += object ? "{}" : "[]";
      return;
    }
    const std::vector<Item>& items = n.items;
    const size_t count = items.size();
    auto leadAt = [&](size_t k) -> std::string_view {
      if (k < count) return items[k].lead;
      if (count >= 2) return items[count - 1].lead;
      // One item on one line gives no blank to copy for the ones after it.
      return items[0].lead.find('\n') != std::string_view::npos ? items[0].lead : " ";
    };
    out += object ? '{' : '[';
    for (size_t k = 0; k < entries.size(); ++k) {
      const Entry& e = entries[k];
      const std::string_view lead = leadAt(k);
      const Place place = placeAfter(lead, at);
      out += lead;
      out += e.key;
      out += e.colon;
      if (e.source)
        emit(*e.source, *e.value, e.role, place);
      else
        writeFresh(out, *e.value, e.role, place);
      if (k + 1 == entries.size()) break;
      if (count >= 2) out += items[std::min(k, count - 2)].post;
      out += ',';
    }
    out += items.back().post;
    out += object ? '}' : ']';
  }
};

}  // namespace

namespace detail {

std::optional<std::string> rewriteSpans(const std::string& original, const Json& value) {
  const Json parsed = Json::parse(original, nullptr, false);
  if (parsed.is_discarded()) return std::nullopt;
  Scanner scan(original);
  Node root;
  size_t begin = 0, end = 0;
  try {
    scan.space();
    begin = scan.pos();
    root = scan.value();
    end = scan.pos();
  } catch (const Malformed&) {
    return std::nullopt;
  }
  attach(root, parsed);
  Writer w;
  w.out.reserve(original.size() + 256);
  w.out += original.substr(0, begin);
  w.emit(root, value, Role::Graph, {"", "\n"});
  w.out += original.substr(end);
  return w.out;
}

}  // namespace detail

std::string rewritePreserving(const std::string& original, const Json& value) {
  if (std::optional<std::string> text = detail::rewriteSpans(original, value)) {
    // One more parse per save, so that no slip in the rewrite can cost the user an edit.
    const Json back = Json::parse(*text, nullptr, false);
    if (!back.is_discarded() && back == value) return std::move(*text);
  }
  return dumpGraphOrdered(value) + "\n";
}

std::string dumpGraphOrdered(const Json& value) {
  std::string out;
  writeFresh(out, value, Role::Graph, {"", "\n"});
  return out;
}

}  // namespace skygraph::app
