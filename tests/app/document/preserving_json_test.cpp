// Saving a graph rewrites only what changed, so that graph files diff well under version control.
#include "app/document/preserving_json.h"

#include <QTest>
#include <fstream>
#include <random>
#include <sstream>

using namespace skygraph;
using namespace skygraph::app;

namespace {

std::string readSource(const char* rel) {
  std::ifstream in(std::string(SKYGRAPH_SOURCE_DIR) + "/" + rel, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

QString q(const std::string& s) {
  return QString::fromStdString(s);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) out.push_back(line);
  return out;
}

// A line diff as version control shows it: the lines of `a` that went and those of `b` that came,
// around a longest common subsequence.
struct LineDiff {
  std::vector<std::string> removed, added;
};

LineDiff diff(const std::string& a_text, const std::string& b_text) {
  const std::vector<std::string> a = lines(a_text), b = lines(b_text);
  std::vector<std::vector<int>> lcs(a.size() + 1, std::vector<int>(b.size() + 1, 0));
  for (size_t i = a.size(); i-- > 0;)
    for (size_t j = b.size(); j-- > 0;)
      lcs[i][j] = a[i] == b[j] ? lcs[i + 1][j + 1] + 1 : std::max(lcs[i + 1][j], lcs[i][j + 1]);
  LineDiff d;
  size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (i < a.size() && j < b.size() && a[i] == b[j]) {
      ++i, ++j;
    } else if (j < b.size() && (i == a.size() || lcs[i][j + 1] >= lcs[i + 1][j])) {
      d.added.push_back(b[j++]);
    } else {
      d.removed.push_back(a[i++]);
    }
  }
  return d;
}

// Whether the keys common to two objects come in the same order, in them and in every object
// below them reached through keys alone (an array's elements may move about).
bool sameKeyOrder(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b) {
  if (!a.is_object() || !b.is_object()) return true;
  std::vector<std::string> in_a, in_b;
  for (const auto& item : a.items())
    if (b.contains(item.key())) in_a.push_back(item.key());
  for (const auto& item : b.items())
    if (a.contains(item.key())) in_b.push_back(item.key());
  if (in_a != in_b) return false;
  for (const std::string& key : in_a)
    if (!sameKeyOrder(a[key], b[key])) return false;
  return true;
}

const char* const kGraphs[] = {"graphs/tutorial/maze2d_radial.json", "graphs/maze2d/dcob.json"};

// The layout GraphDocument adds on its first save.
Json withLayout(Json graph) {
  Json layout = Json::object();
  int i = 0;
  for (const Json& n : graph["nodes"]) {
    layout[n["id"].get<std::string>()] = {{"x", 260.0 * (i % 4)}, {"y", 180.0 * (i / 4)}};
    ++i;
  }
  graph["ui"] = {{"nodes", layout}};
  return graph;
}

// Random edits for the property test: strings with escapes and non-ASCII, numbers of all kinds.
class Editor {
 public:
  explicit Editor(unsigned seed) : rng_(seed) {}

  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

  std::string text() {
    static const char* const words[] = {"x",
                                        "id",
                                        "value",
                                        "quote\"d",
                                        "back\\slash",
                                        "tab\t",
                                        "line\nfeed",
                                        "caf\xC3\xA9",
                                        "\xE6\x97\xA5\xE6\x9C\xAC",
                                        "\xF0\x9F\x98\x80",
                                        "\x01",
                                        ""};
    return words[pick(static_cast<int>(std::size(words)))];
  }

  Json scalar() {
    switch (pick(7)) {
      case 0:
        return pick(1000) - 500;
      case 1:
        return std::uniform_real_distribution<double>(-1e6, 1e6)(rng_);
      case 2:
        return text();
      case 3:
        return pick(2) == 1;
      case 4:
        return nullptr;
      case 5:
        return 18446744073709551615ull;
      default:
        return 0.1 * pick(30);
    }
  }

  Json value(int depth = 0) {
    const int kind = depth > 2 ? 0 : pick(4);
    if (kind < 2) return scalar();
    Json out = kind == 2 ? Json::object() : Json::array();
    for (int n = pick(4); n > 0; --n) {
      if (out.is_object())
        out[text()] = value(depth + 1);
      else
        out.push_back(value(depth + 1));
    }
    return out;
  }

  void edit(Json& doc) {
    std::vector<Json::json_pointer> paths;
    collect(doc, Json::json_pointer(), paths);
    const Json::json_pointer at = paths[pick(static_cast<int>(paths.size()))];
    Json& v = doc[at];
    const int op = pick(7);
    if (op == 1 && v.is_object()) {
      v[text()] = value();
    } else if (op == 2 && v.is_object() && !v.empty()) {
      auto it = v.begin();
      std::advance(it, pick(static_cast<int>(v.size())));
      v.erase(it);
    } else if (op == 3 && v.is_array()) {
      // A copy of a sibling now and then, so that equal elements must be told apart.
      Json e = !v.empty() && pick(2) ? v[pick(static_cast<int>(v.size()))] : value();
      v.insert(v.begin() + pick(static_cast<int>(v.size()) + 1), std::move(e));
    } else if (op == 4 && v.is_array() && !v.empty()) {
      v.erase(v.begin() + pick(static_cast<int>(v.size())));
    } else if (op == 5 && v.is_array() && v.size() >= 2) {
      std::swap(v[pick(static_cast<int>(v.size()))], v[pick(static_cast<int>(v.size()))]);
    } else if (!at.empty()) {
      v = op == 6 ? value() : scalar();
    }
  }

 private:
  static void collect(const Json& v, const Json::json_pointer& at,
                      std::vector<Json::json_pointer>& out) {
    out.push_back(at);
    if (v.is_object())
      for (const auto& item : v.items()) collect(item.value(), at / item.key(), out);
    else if (v.is_array())
      for (size_t i = 0; i < v.size(); ++i) collect(v[i], at / i, out);
  }

  std::mt19937 rng_;
};

}  // namespace

class PreservingJsonTest : public QObject {
  Q_OBJECT

 private slots:
  void unchangedGraphIsWrittenByteForByte() {
    for (const char* rel : kGraphs) {
      const std::string text = readSource(rel);
      QVERIFY(!text.empty());
      QCOMPARE(q(rewritePreserving(text, Json::parse(text))), q(text));
    }
  }

  void movingANodeChangesItsTwoLines() {
    for (const char* rel : kGraphs) {
      const std::string text = readSource(rel);
      Json graph = withLayout(Json::parse(text));
      // The first save only appends the layout after "links", whose bracket gains a comma.
      const std::string saved = rewritePreserving(text, graph);
      const LineDiff first = diff(text, saved);
      QCOMPARE(static_cast<int>(first.removed.size()), 1);
      QCOMPARE(q(first.removed[0]), QString("  ]"));
      QCOMPARE(q(first.added[0]), QString("  ],"));
      QCOMPARE(q(first.added[1]), QString("  \"ui\": {"));

      graph["ui"]["nodes"]["maze"] = {{"x", 312.5}, {"y", -40.0}};
      const std::string moved = rewritePreserving(saved, graph);
      const LineDiff d = diff(saved, moved);
      QCOMPARE(static_cast<int>(d.removed.size()), 2);
      QCOMPARE(static_cast<int>(d.added.size()), 2);
      QCOMPARE(q(d.added[0]), QString("        \"x\": 312.5,"));
      QCOMPARE(q(d.added[1]), QString("        \"y\": -40.0"));
      QVERIFY(Json::parse(moved) == graph);
    }
  }

  void changingOneParameterChangesOneLine() {
    for (const char* rel : kGraphs) {
      const std::string text = readSource(rel);
      Json graph = Json::parse(text);
      graph["params"]["max_time"]["value"] = 20.5;
      const LineDiff d = diff(text, rewritePreserving(text, graph));
      QCOMPARE(static_cast<int>(d.removed.size()), 1);
      QCOMPARE(static_cast<int>(d.added.size()), 1);
      QCOMPARE(q(d.added[0]), QString("      \"value\": 20.5,"));

      graph = Json::parse(text);
      graph["nodes"][0]["params"]["dt"] = 0.005;
      const LineDiff node = diff(text, rewritePreserving(text, graph));
      QCOMPARE(static_cast<int>(node.removed.size()), 1);
      QCOMPARE(static_cast<int>(node.added.size()), 1);
      QCOMPARE(q(node.added[0]), QString("        \"dt\": 0.005"));
    }
  }

  void addingANodeOnlyInsertsIt() {
    for (const char* rel : kGraphs) {
      const std::string text = readSource(rel);
      Json graph = Json::parse(text);
      graph["nodes"].push_back({{"type", "Plot"}, {"params", {{"window", 10}}}, {"id", "plot"}});
      const std::string out = rewritePreserving(text, graph);
      std::string expected = text;
      expected.insert(expected.find("\n  ],\n  \"links\""),
                      ",\n    {\n      \"id\": \"plot\",\n      \"type\": \"Plot\",\n"
                      "      \"params\": {\n        \"window\": 10\n      }\n    }");
      QCOMPARE(q(out), q(expected));
      // Every original line stays, in order, but perhaps the last node's brace, which gains a
      // comma (depending on how the diff pairs up the braces).
      const LineDiff d = diff(text, out);
      QVERIFY(d.removed.size() <= 1);
      QCOMPARE(d.added.size(), 7 + d.removed.size());
      qInfo("%s: +%zu -%zu", rel, d.added.size(), d.removed.size());
    }
  }

  void removingANodeOnlyDeletesIt() {
    for (const char* rel : kGraphs) {
      const std::string text = readSource(rel);
      Json graph = Json::parse(text);
      graph["nodes"].erase(2);  // "bf", in the middle
      const std::string out = rewritePreserving(text, graph);
      const std::string block = "\n    {\n      \"id\": \"bf\",\n      \"type\": \"NGnet\"\n    },";
      std::string expected = text;
      expected.erase(expected.find(block), block.size());
      QCOMPARE(q(out), q(expected));
      const LineDiff d = diff(text, out);
      QVERIFY(d.added.empty());
      QCOMPARE(static_cast<int>(d.removed.size()), 4);
      QVERIFY(Json::parse(out) == graph);
    }
  }

  void handFormattingOfUnchangedKeysStays() {
    const std::string one_line = "{\"b\": [1, 2], \"a\": {\"x\": 1}}\n";
    Json v = Json::parse(one_line);
    v["a"]["x"] = 2;
    QCOMPARE(q(rewritePreserving(one_line, v)), QString("{\"b\": [1, 2], \"a\": {\"x\": 2}}\n"));
    v["a"]["y"] = {{"k", {3, 4}}};
    QCOMPARE(q(rewritePreserving(one_line, v)),
             QString("{\"b\": [1, 2], \"a\": {\"x\": 2, \"y\": {\"k\": [3, 4]}}}\n"));

    const std::string odd =
        "{\n"
        "   \"b\" :[1,2 ,  3],\n"
        "\t\"a\":   { \"x\" : 1 ,\"y\":[ ] } ,\n"
        "   \"c\" : {\n"
        "        \"deep\":  true\n"
        "   }\n"
        "}";
    v = Json::parse(odd);
    v["a"]["x"] = 5;
    QCOMPARE(q(rewritePreserving(odd, v)), q("{\n"
                                             "   \"b\" :[1,2 ,  3],\n"
                                             "\t\"a\":   { \"x\" : 5 ,\"y\":[ ] } ,\n"
                                             "   \"c\" : {\n"
                                             "        \"deep\":  true\n"
                                             "   }\n"
                                             "}"));
    // A new key comes after the old ones and takes the blanks of the place it lands in.
    v.erase("c");
    v["c2"] = {{"n", 1}};
    QCOMPARE(q(rewritePreserving(odd, v)), q("{\n"
                                             "   \"b\" :[1,2 ,  3],\n"
                                             "\t\"a\":   { \"x\" : 5 ,\"y\":[ ] } ,\n"
                                             "   \"c2\": {\n"
                                             "     \"n\": 1\n"
                                             "   }\n"
                                             "}"));
  }

  void keysAndStringsKeepTheirEscapes() {
    const std::string text =
        "{\n"
        "  \"k\\u00e9y\": \"caf\\u00e9 \\\"quoted\\\"\\n\",\n"
        "  \"\xE6\x97\xA5\": {\"\\\"q\\\"\": \"\\/\", \"n\": 1},\n"
        "  \"n\": 1\n"
        "}\n";
    Json v = Json::parse(text);
    QCOMPARE(v.count("k\xC3\xA9y"), size_t(1));
    v["\xE6\x97\xA5"]["n"] = 2;
    v["n"] = 2;
    QCOMPARE(q(rewritePreserving(text, v)),
             q("{\n"
               "  \"k\\u00e9y\": \"caf\\u00e9 \\\"quoted\\\"\\n\",\n"
               "  \"\xE6\x97\xA5\": {\"\\\"q\\\"\": \"\\/\", \"n\": 2},\n"
               "  \"n\": 2\n"
               "}\n"));
  }

  void duplicateKeysReadAsJsonReadsThem() {
    // Json keeps the last of duplicate keys, so the rewrite keeps only that one.
    const std::string text = "{\"a\": 1, \"b\": 2, \"a\": {\"z\": 3}}";
    Json v = Json::parse(text);
    v["b"] = 4;
    QCOMPARE(q(rewritePreserving(text, v)), QString("{\"b\": 4, \"a\": {\"z\": 3}}"));
  }

  void windowsLineEndingsStay() {
    const std::string text = "{\r\n  \"a\": 1,\r\n  \"b\": 2\r\n}\r\n";
    Json v = Json::parse(text);
    v["b"] = {{"c", 1}};
    QCOMPARE(q(rewritePreserving(text, v)),
             QString("{\r\n  \"a\": 1,\r\n  \"b\": {\r\n    \"c\": 1\r\n  }\r\n}\r\n"));
  }

  void freshDumpFollowsTheReadingOrder() {
    const Json graph = {
        {"ui", {{"nodes", {{"a", {{"y", 0}, {"x", 0}}}}}}},
        {"links", {{{"to", "b.in"}, {"from", "a.out"}}}},
        {"nodes", {{{"type", "T"}, {"params", {{"p", 1}}}, {"id", "a"}, {"extra", 1}}}},
        {"composites",
         {{"C",
           {{"ports", Json::object()}, {"nodes", Json::array()}, {"params", Json::object()}}}}},
        {"run", {{"seed", 1}}},
        {"params", {{"p", {{"help", "h"}, {"value", 1}}}}},
        {"description", "d"},
        {"name", "n"},
        {"skygraph", 1},
        {"aardvark", true}};
    QCOMPARE(q(dumpGraphOrdered(graph)), q(R"({
  "skygraph": 1,
  "name": "n",
  "description": "d",
  "params": {
    "p": {
      "value": 1,
      "help": "h"
    }
  },
  "run": {
    "seed": 1
  },
  "composites": {
    "C": {
      "params": {},
      "nodes": [],
      "ports": {}
    }
  },
  "nodes": [
    {
      "id": "a",
      "type": "T",
      "params": {
        "p": 1
      },
      "extra": 1
    }
  ],
  "links": [
    {
      "from": "a.out",
      "to": "b.in"
    }
  ],
  "ui": {
    "nodes": {
      "a": {
        "x": 0,
        "y": 0
      }
    }
  },
  "aardvark": true
})"));
    // Outside a graph's own keys, the order is dump's.
    const Json plain = {{"b", {3, {{"z", 1}, {"a", nullptr}}}}, {"a", "\xC3\xA9\n"}};
    QCOMPARE(q(dumpGraphOrdered(plain)), q(plain.dump(2)));
  }

  void unreadableOriginalFallsBackToAFreshDump() {
    const Json v = Json::parse(readSource(kGraphs[0]));
    for (const std::string bad : {"", "{ nope", "{\"a\": 1,}", "[1] [2]"}) {
      const std::string out = rewritePreserving(bad, v);
      QCOMPARE(q(out), q(dumpGraphOrdered(v) + "\n"));
      QVERIFY(out.starts_with("{\n  \"skygraph\": 1,\n  \"name\": "));
      QVERIFY(!detail::rewriteSpans(bad, v).has_value());
    }
    // Another kind of value than the file held is written anew as well.
    QCOMPARE(q(rewritePreserving("[1, 2]\n", v)), q(dumpGraphOrdered(v) + "\n"));
  }

  void randomEditsAlwaysReadBackAsTheValue() {
    for (const char* rel : kGraphs) {
      std::string text = readSource(rel);
      Json graph = Json::parse(text);
      Editor editor(20240611u);
      for (int i = 0; i < 500; ++i) {
        editor.edit(graph);
        const std::optional<std::string> out = detail::rewriteSpans(text, graph);
        QVERIFY(out.has_value());
        const Json back = Json::parse(*out, nullptr, false);
        QVERIFY2(!back.is_discarded() && back == graph,
                 qPrintable(QString("edit %1 of %2:\n%3").arg(i).arg(rel).arg(q(*out))));
        QVERIFY2(
            sameKeyOrder(nlohmann::ordered_json::parse(text), nlohmann::ordered_json::parse(*out)),
            qPrintable(QString("edit %1 of %2").arg(i).arg(rel)));
        // Saving again without an edit changes nothing.
        QCOMPARE(q(*detail::rewriteSpans(*out, graph)), q(*out));
        text = *out;
      }
    }
  }
};

QTEST_APPLESS_MAIN(PreservingJsonTest)
#include "preserving_json_test.moc"
