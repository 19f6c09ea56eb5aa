// Bad input: every graph file in tests/engine/bad_graphs/ must be refused with the exact problem
// (file:line:column: message) listed here, and the command line must refuse bad arguments.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/file/graph_file.h"
#include "tests/support/cli.h"
#include "tests/support/graph_texts.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

fs::path badGraphsDir() { return test::sourceDir() / "tests" / "engine" / "bad_graphs"; }

struct BadCase {
  const char* file;     // in bad_graphs/
  int line;             // where the expected problem is
  int column;
  const char* message;  // a part of its message; "{dir}" stands for the bad_graphs folder
  int count = 1;        // how many problems the file gives in all
  const char* in = "";  // the file the problem is in, when not `file` (relative to bad_graphs/)
};

std::ostream& operator<<(std::ostream& os, const BadCase& c) { return os << c.file; }

// Read off `skygraph-run validate` on each file.
const BadCase kCases[] = {
    // Malformed JSON.
    {"json_missing_comma.json", 5, 5, "malformed JSON: expected ',' or ']' in a list, found '{'"},
    {"json_trailing_garbage.json", 5, 1,
     "malformed JSON: unexpected text after the end of the JSON document"},
    {"json_unterminated_string.json", 3, 11, "malformed JSON: unterminated string"},
    {"json_unterminated_string_eof.json", 3, 11, "malformed JSON: unterminated string"},
    {"json_bad_escape.json", 3, 15, "malformed JSON: unknown escape '\\q'"},
    {"json_duplicate_key.json", 4, 3, "malformed JSON: duplicate key \"skygraph\""},
    {"json_empty.json", 1, 1, "malformed JSON: unexpected end of file, expected a value"},
    {"json_too_deep.json", 4, 72, "malformed JSON: nested too deep (more than 64 levels)"},
    // The document.
    {"not_object.json", 1, 1, "a graph file must be a JSON object"},
    {"missing_version.json", 1, 1,
     "missing \"skygraph\": the format version (this build writes 1)"},
    {"version_not_integer.json", 2, 15,
     "\"skygraph\" must be the format version as an integer, not the string \"1\""},
    {"version_0.json", 2, 15, "unknown format version 0 (this build reads versions 1 to 1)"},
    {"version_99.json", 2, 15, "unknown format version 99 (this build reads versions 1 to 1)"},
    {"version_overflow.json", 2, 15, "unknown format version 4294967297"},
    {"unknown_top_key.json", 3, 3,
     "unknown key \"nodez\" (did you mean 'nodes'?) (allowed: skygraph, name, description, "
     "params, nodes, links, composites, run, ui)"},
    {"run_episodes_zero.json", 3, 23, "run.episodes must be an integer >= 1"},
    {"run_seed_negative.json", 3, 35, "run.seed must be an integer >= 0"},
    {"run_out_key.json", 3, 27, "unknown key \"out\" (allowed: episodes, seed)"},
    // Nodes.
    {"unknown_node_type.json", 5, 29,
     "node 'count': unknown node type 'Countr' (did you mean 'Counter'?)"},
    {"duplicate_node_id.json", 6, 12, "duplicate node id 'count'"},
    {"invalid_node_id.json", 5, 12,
     "invalid node id 'my counter!' (use letters, digits, '_' and '-')"},
    {"no_episode_loop.json", 3, 12,
     "the graph has no EpisodeLoop node: nothing would drive the run"},
    {"two_episode_loops.json", 6, 5,
     "node 'loop2' is a second EpisodeLoop (the first is 'loop'); a graph has exactly one"},
    {"loop_never_ends.json", 4, 82,
     "node 'loop' (EpisodeLoop): parameter 'max_steps': max_time and max_steps are both 0: an "
     "episode that no module ends would never end"},
    // Parameters.
    {"missing_required_param.json", 6, 5,
     "node 'learner' (TabularQ): missing required parameter 'states' (int: Number of discrete "
     "states.)"},
    {"param_wrong_type.json", 6, 64,
     "node 'learner' (TabularQ): parameter 'states': expected an integer, got the string "
     "\"seven\""},
    {"param_int_overflow.json", 6, 64,
     "node 'learner' (TabularQ): parameter 'states': 3000000000 is too large for an integer"},
    {"param_out_of_range.json", 6, 76,
     "node 'learner' (TabularQ): parameter 'alpha': 1.5 is out of range: must be in [0, 1]"},
    {"unknown_param.json", 6, 67,
     "node 'learner' (TabularQ) has no parameter 'alpah' (did you mean 'alpha'?)"},
    {"undefined_param_ref.json", 7, 76,
     "undefined graph parameter '$alhpa' (did you mean 'alpha'?)"},
    // Links.
    {"link_missing_node.json", 8, 41, "link to a missing node 'cuont' (did you mean 'count'?)"},
    {"link_missing_port.json", 8, 41,
     "node 'count' (Counter) has no port 'tik' (did you mean 'tick'?) (its ports: tick, clear, "
     "count)"},
    {"link_bad_from.json", 8, 14, "'loop' is not of the form \"node.port\""},
    {"link_not_object.json", 8, 5,
     "a link must be {\"from\": \"node.port\", \"to\": \"node.port\"}"},
    {"type_mismatch.json", 8, 5,
     "cannot link 'loop.time' (out real) to 'learner.state' (in int): types differ (real vs int)"},
    {"inport_as_source.json", 10, 5,
     "cannot link 'learner.state' (in int) to 'loop.episode' (out int): a link must start at an "
     "out-port or a signal"},
    {"signal_into_data_inport.json", 9, 5,
     "cannot link 'walk.reward' (signal real) to 'learner.state' (in int): a signal links to a "
     "slot, not to a data in-port"},
    {"two_links_single_inport.json", 10, 5,
     "cannot link 'loop.episode' (out int) to 'learner.state' (in int): 'learner.state' takes a "
     "single link and already has one"},
    {"unlinked_required_inport.json", 5, 5,
     "node 'learner' (TabularQ): in-port 'state' (int) is not linked"},
    // Composites and libraries.
    {"composite_self_direct.json", 7, 33, "composite 'Loopy' includes itself (Loopy -> Loopy)"},
    // An exported port with no usable target crashed the loader (it took the type of none).
    {"composite_port_no_target.json", 4, 83, "an exported port must be \"node.port\""},
    {"composite_self_indirect.json", 8, 37, "composite 'A' includes itself (A -> B -> A)"},
    {"composite_unknown_param.json", 15, 49,
     "node 'agent' (composite Agent) has no parameter 'alpah' (did you mean 'alpha'?)"},
    {"composite_port_not_exported.json", 18, 14,
     "composite node 'agent' (Agent) exports no port 'action' (it exports: state, step)"},
    // One problem: not also "exports no port 'state' (it exports: none)" at the link.
    {"composite_inner_error.json", 5, 37,
     "node 'agent/q': unknown node type 'TabulrQ' (did you mean 'TabularQ'?)"},
    {"library_missing_file.json", 3, 27,
     "library file '{dir}/lib/no_such_library.json': cannot read the file: it does not exist"},
    {"library_missing_composite.json", 3, 27,
     "library 'lib/counters.json' defines no composite 'Agent'"},
    // One problem: not also "library 'libNN.json' defines no composite 'Deep'" from each library
    // of the chain and the graph file.
    {"library_too_deep.json", 4, 26,
     "library files nested too deep (more than 8 levels) at 'lib09.json'", 1,
     "lib_chain/lib08.json"},
    // Several problems at once (each is checked in SeveralProblemsAreAllReported).
    {"several_problems.json", 3, 3, "unknown key \"nodez\" (did you mean 'nodes'?)", 7},
    // Maze2D's own checks (the Maze2D issue), on the shipped DCOB graph with one thing wrong.
    {"maze_zero_length_wall.json", 5, 89,
     "node 'maze' (Maze2D): parameter 'walls': wall 0 has zero length at (0.2, 0.3)"},
    {"maze_start_in_wall.json", 5, 89,
     "node 'maze' (Maze2D): parameter 'start': start (-0.6, 0) lies on wall 1"},
    {"maze_start_outside.json", 5, 89,
     "node 'maze' (Maze2D): parameter 'start': start (1.5, 0) is outside the plane"},
    {"maze_goal_radius_zero.json", 5, 95,
     "node 'maze' (Maze2D): parameter 'goal_radius': goal radius must be positive, got 0"},
    {"maze_unknown_layout.json", 5, 59,
     "node 'maze' (Maze2D): parameter 'layout': no layout 7 (known: 0, 1, 2, 3, 4, 10)"},
    {"ngnet_singular_covariance.json", 6, 66,
     "node 'bf' (NGnet): parameter 'inverse_variance': must be > 0: a zero makes the covariance "
     "singular"},
    {"dcob_no_actions.json", 7, 67,
     "node 'dcob' (DCOB): parameter 'interval_factors': the set I is empty: DCOB would have no "
     "actions"},
    {"qlambda_alpha_out_of_range.json", 9, 92,
     "node 'learner' (QLambda): parameter 'alpha0': 1.5 is out of range: must be in [0, 1]"},
    {"qlambda_tau_negative.json", 9, 127,
     "node 'learner' (QLambda): parameter 'tau0': -0.1 is out of range: must be >= 0"},
    // The humanoid's DoF configurations and the NGnet's BF files (the HumanoidML issue).
    {"humanoid_coupling_wrong_size.json", 6, 63,
     "node 'n' (HumanoidDoF): parameter 'coupling': C_U has 16 rows; it needs one per joint (17)"},
    {"humanoid_coupling_joint_twice.json", 6, 63,
     "node 'n' (HumanoidDoF): parameter 'coupling': joint q8 is in two groups (columns 0 and 1)"},
    {"humanoid_dof_unknown.json", 6, 58,
     "node 'n' (HumanoidDoF): parameter 'dof': no DoF configuration 8 (the thesis defines 3, 4, "
     "5, 6, 7 and 16)"},
    {"ngnet_bf_file_missing.json", 6, 78,
     "node 'n' (NGnet): parameter 'bf_file': BF file '{dir}/no_such_bfs.json': cannot read the "
     "file: it does not exist"},
    {"qlambda_unknown_trace.json", 9, 161,
     "node 'learner' (QLambda): parameter 'trace': \"dutch\" is not one of \"replacing\", "
     "\"replacing_max\", \"accumulating\""},
};

std::string replaceDir(std::string s) {
  const std::string key = "{dir}";
  const auto at = s.find(key);
  if (at != std::string::npos) s.replace(at, key.size(), badGraphsDir().string());
  return s;
}

bool samePath(const std::string& a, const fs::path& b) {
  return fs::path(a).lexically_normal() == b.lexically_normal();
}

class BadGraph : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadGraph, GivesTheExpectedProblem) {
  const BadCase& c = GetParam();
  const fs::path file = badGraphsDir() / c.file;
  ASSERT_TRUE(fs::is_regular_file(file)) << file;
  const fs::path in = std::string(c.in).empty() ? file : badGraphsDir() / c.in;
  const std::string message = replaceDir(c.message);

  const LoadResult r = loadGraphFile(file, test::registry());
  EXPECT_FALSE(r.ok()) << "the graph was built";
  EXPECT_EQ(r.graph, nullptr);
  const std::string all = formatProblems(r.problems);

  bool found = false;
  for (const Problem& p : r.problems)
    found = found || (samePath(p.file, in) && p.pos.line == c.line && p.pos.column == c.column &&
                      p.message.find(message) != std::string::npos);
  EXPECT_TRUE(found) << "expected " << in.string() << ":" << c.line << ":" << c.column << ": ..."
                     << message << "...\ngot:\n"
                     << all;
  EXPECT_EQ(r.problems.size(), static_cast<size_t>(c.count)) << all;
}

INSTANTIATE_TEST_SUITE_P(Files, BadGraph, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<BadCase>& param_info) {
                           std::string name = fs::path(param_info.param.file).stem().string();
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

// Every file in bad_graphs/ is in the table: a file added without its expected problem fails.
TEST(BadGraphTable, ListsEveryFile) {
  std::vector<std::string> listed;
  for (const BadCase& c : kCases) listed.emplace_back(c.file);
  for (const auto& e : fs::directory_iterator(badGraphsDir())) {
    if (!e.is_regular_file() || e.path().extension() != ".json") continue;
    const std::string name = e.path().filename().string();
    EXPECT_NE(std::find(listed.begin(), listed.end(), name), listed.end())
        << name << " has no row in kCases";
  }
  EXPECT_GE(listed.size(), 30u);
}

TEST(BadGraphTable, SeveralProblemsAreAllReported) {
  const fs::path file = badGraphsDir() / "several_problems.json";
  const LoadResult r = loadGraphFile(file, test::registry());
  EXPECT_FALSE(r.ok());
  struct Expected {
    int line, column;
    const char* message;
  };
  const Expected expected[] = {
      {3, 3, "unknown key \"nodez\" (did you mean 'nodes'?)"},
      {5, 60, "node 'loop' (EpisodeLoop): parameter 'dt': -1 is out of range: must be >= 1e-09"},
      {6, 60, "node 'walk' (ChainWalk): parameter 'slip': 2 is out of range: must be in [0, 1]"},
      {7, 67, "node 'learner' (TabularQ) has no parameter 'alpah' (did you mean 'alpha'?)"},
      {8, 29, "node 'extra': unknown node type 'Countr' (did you mean 'Counter'?)"},
      {11, 41, "node 'learner' (TabularQ) has no port 'stepp' (did you mean 'step'?)"},
      {13, 5,
       "cannot link 'loop.time' (out real) to 'learner.state' (in int): types differ (real vs int)"},
  };
  ASSERT_EQ(r.problems.size(), std::size(expected)) << formatProblems(r.problems);
  for (size_t i = 0; i < r.problems.size(); ++i) {
    const Problem& p = r.problems[i];
    EXPECT_TRUE(samePath(p.file, file)) << p.format();
    EXPECT_EQ(p.pos.line, expected[i].line) << p.format();
    EXPECT_EQ(p.pos.column, expected[i].column) << p.format();
    EXPECT_NE(p.message.find(expected[i].message), std::string::npos) << p.format();
  }
}

// Files above the size limit are made here rather than kept in the repository.
void writeLargeGraph(const fs::path& p, size_t size) {
  std::string text = "{\"skygraph\": 1}";
  text.resize(size, ' ');
  std::ofstream out(p, std::ios::binary);
  out << text;
}

TEST(BadGraphFile, TooLarge) {
  const fs::path dir = test::freshDir("bad-graph-too-large");
  const fs::path file = dir / "huge.json";
  const size_t limit = JsonLimits{}.max_bytes;
  writeLargeGraph(file, limit + 100);
  const LoadResult r = loadGraphFile(file, test::registry());
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.problems.size(), 1u) << formatProblems(r.problems);
  EXPECT_EQ(r.problems[0].format(), file.string() + ": file too large (" +
                                        std::to_string(limit + 100) + " bytes; the limit is " +
                                        std::to_string(limit) + ")");
  fs::remove_all(dir);
}

TEST(BadGraphFile, LibraryTooLarge) {
  const fs::path dir = test::freshDir("bad-graph-library-too-large");
  const size_t limit = JsonLimits{}.max_bytes;
  writeLargeGraph(dir / "lib.json", limit + 100);
  {
    std::ofstream out(dir / "graph.json");
    out << "{\"skygraph\": 1, \"composites\": {\"X\": \"lib.json\"},\n"
           " \"nodes\": [{\"id\": \"loop\", \"type\": \"EpisodeLoop\"}]}\n";
  }
  const LoadResult r = loadGraphFile(dir / "graph.json", test::registry());
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.problems.size(), 1u) << formatProblems(r.problems);
  // Reported where the graph names the library.
  EXPECT_EQ(r.problems[0].format(), (dir / "graph.json").string() + ":1:37: library file '" +
                                        (dir / "lib.json").string() + "': file too large (" +
                                        std::to_string(limit + 100) + " bytes; the limit is " +
                                        std::to_string(limit) + ")");
  fs::remove_all(dir);
}

// The command line.

using test::CliResult;
using test::runCli;

TEST(BadGraphCli, ValidateReportsPlaceAndMessage) {
  const std::string file = (badGraphsDir() / "unknown_top_key.json").string();
  const CliResult r = runCli({"validate", file});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(file + ":3:3: unknown key \"nodez\" (did you mean 'nodes'?)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("1 problem in " + file), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(BadGraphCli, ValidateReportsMalformedJson) {
  const std::string file = (badGraphsDir() / "json_missing_comma.json").string();
  const CliResult r = runCli({"validate", file});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(file + ":5:5: malformed JSON: expected ',' or ']' in a list, found '{'"),
            std::string::npos)
      << r.err;
}

TEST(BadGraphCli, ValidateReportsEveryProblem) {
  const std::string file = (badGraphsDir() / "several_problems.json").string();
  const CliResult r = runCli({"validate", file});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(file + ":8:29: node 'extra': unknown node type 'Countr'"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(file + ":13:5: cannot link 'loop.time' (out real) to 'learner.state'"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("7 problems in " + file), std::string::npos) << r.err;
}

TEST(BadGraphCli, RunRefusesABadGraph) {
  const fs::path out = test::freshDir("bad-graph-cli-run");
  const std::string file = (badGraphsDir() / "type_mismatch.json").string();
  const CliResult r = runCli({"run", file, "--out", (out / "run").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(file + ":8:5: cannot link 'loop.time' (out real) to 'learner.state' (in "
                              "int): types differ (real vs int)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out / "run")) << "a run directory was written for a refused graph";
  fs::remove_all(out);
}

TEST(BadGraphCli, MissingGraphFile) {
  const std::string file = (badGraphsDir() / "there_is_no_such_file.json").string();
  const CliResult r = runCli({"validate", file});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(file + ": cannot read the file: it does not exist"), std::string::npos)
      << r.err;
}

struct BadArgs {
  const char* name;
  std::vector<std::string> args;
  const char* message;
};

std::ostream& operator<<(std::ostream& os, const BadArgs& c) { return os << c.name; }

class BadGraphCliArgs : public ::testing::TestWithParam<BadArgs> {};

TEST_P(BadGraphCliArgs, ExitWithUsage) {
  const BadArgs& c = GetParam();
  const CliResult r = runCli(c.args);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(std::string("skygraph-run: ") + c.message), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("usage:"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

std::string tutorialGraph() {
  return (test::sourceDir() / "graphs" / "tutorial" / "chain_walk.json").string();
}

INSTANTIATE_TEST_SUITE_P(
    Args, BadGraphCliArgs,
    ::testing::Values(
        BadArgs{"no_command", {}, "no command given"},
        BadArgs{"unknown_command", {"frobnicate"}, "unknown command 'frobnicate'"},
        BadArgs{"unknown_option",
                {"validate", tutorialGraph(), "--frob"},
                "unknown option '--frob' for this command"},
        BadArgs{"episodes_not_a_number",
                {"run", tutorialGraph(), "--episodes", "abc"},
                "--episodes needs a whole number >= 1, not 'abc'"},
        BadArgs{"episodes_zero",
                {"run", tutorialGraph(), "--episodes", "0"},
                "--episodes needs a whole number >= 1, not '0'"},
        BadArgs{"seed_negative",
                {"run", tutorialGraph(), "--seed", "-1"},
                "--seed needs a whole number >= 0, not '-1'"},
        BadArgs{"run_without_file", {"run"}, "run needs exactly one GRAPH file"},
        BadArgs{"validate_without_file", {"validate"}, "validate needs exactly one GRAPH file"},
        BadArgs{"set_without_equals",
                {"run", tutorialGraph(), "--set", "slip"},
                "--set needs NAME=VALUE, not 'slip'"},
        BadArgs{"option_without_value",
                {"run", tutorialGraph(), "--episodes"},
                "option --episodes needs a value"},
        BadArgs{"draw_not_a_list",
                {"render", tutorialGraph(), "--draw", "3,,x"},
                "--draw needs episode numbers >= 0 separated by commas, not '3,,x'"},
        BadArgs{"draw_negative",
                {"render", tutorialGraph(), "--draw", "-2"},
                "--draw needs episode numbers >= 0 separated by commas, not '-2'"},
        BadArgs{"sheet_from_negative",
                {"render", tutorialGraph(), "--sheet-from", "-1"},
                "--sheet-from needs a time in seconds >= 0, not '-1'"},
        BadArgs{"sheet_frames_zero",
                {"render", tutorialGraph(), "--sheet-frames", "0"},
                "--sheet-frames needs a number of frames from 1 to 30, not '0'"},
        BadArgs{"sheet_frames_too_many",
                {"render", tutorialGraph(), "--sheet-frames", "31"},
                "--sheet-frames needs a number of frames from 1 to 30, not '31'"},
        BadArgs{"seed_leading_space",
                {"run", tutorialGraph(), "--seed", " 5"},
                "--seed needs a whole number >= 0, not ' 5'"},
        BadArgs{"seed_plus",
                {"run", tutorialGraph(), "--seed", "+5"},
                "--seed needs a whole number >= 0, not '+5'"},
        BadArgs{"seed_past_64_bits",
                {"run", tutorialGraph(), "--seed", "18446744073709551616"},
                "--seed needs a whole number >= 0, not '18446744073709551616'"},
        BadArgs{"episodes_trailing_space",
                {"run", tutorialGraph(), "--episodes", "5 "},
                "--episodes needs a whole number >= 1, not '5 '"},
        BadArgs{"keep_checkpoints_wraps_to_zero",
                {"run", tutorialGraph(), "--keep-checkpoints", "4294967296"},
                "--keep-checkpoints needs a whole number from 1 to 1000000, not '4294967296'"},
        BadArgs{"keep_checkpoints_zero",
                {"run", tutorialGraph(), "--keep-checkpoints", "0"},
                "--keep-checkpoints needs a whole number from 1 to 1000000, not '0'"},
        BadArgs{"max_modules_zero",
                {"validate", tutorialGraph(), "--max-modules", "0"},
                "--max-modules needs a whole number >= 1, not '0'"},
        BadArgs{"escape_sequence_in_an_argument",
                {"validate", tutorialGraph(), "--\x1b]0;owned\x07"},
                "unknown option '--\\x1b]0;owned\\x07' for this command"}),
    [](const ::testing::TestParamInfo<BadArgs>& param_info) {
      return std::string(param_info.param.name);
    });

// Files a node reads, strings, numbers and sizes that a hostile file can choose.

// The tutorial maze graph with its NGnet reading the BFs from `bf_file`.
std::string mazeReadingBfFile(const std::string& bf_file) {
  Json g = Json::parse(test::readText(test::sourceDir() / "graphs/tutorial/maze2d_radial.json"));
  for (Json& n : g["nodes"])
    if (n["id"] == "bf") n["params"] = {{"allocation", "file"}, {"bf_file", bf_file}};
  return g.dump(1);
}

TEST(BadGraphFile, NodeInputFilesMustBeRegularFilesWithinTheLimit) {
  const fs::path dir = test::freshDir("bad-graph-bf-special");
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const fs::path huge = dir / "huge.json";
  { std::ofstream(huge) << "{}"; }
  fs::resize_file(huge, JsonLimits{}.max_bytes + 1);  // sparse: costs no disk
  for (const auto& [file, message] : std::vector<std::pair<std::string, std::string>>{
           {"/dev/zero", "cannot read the file: it is not a regular file"},
           {fifo.string(), "cannot read the file: it is not a regular file"},
           {dir.string(), "cannot read the file: it is not a regular file"},
           {huge.string(), "file too large (" + std::to_string(JsonLimits{}.max_bytes + 1) +
                               " bytes; the limit is " + std::to_string(JsonLimits{}.max_bytes) +
                               ")"}}) {
    const LoadResult r = loadGraphText(mazeReadingBfFile(file), "maze.json", dir, test::registry());
    ASSERT_FALSE(r.ok()) << file;
    ASSERT_EQ(r.problems.size(), 1u) << formatProblems(r.problems);
    EXPECT_NE(r.problems[0].message.find("parameter 'bf_file': BF file '" + file + "': " + message),
              std::string::npos)
        << r.problems[0].format();
  }
}

TEST(BadGraphFile, InvalidUtf8IsRefusedWithItsPlace) {
  for (const char* bytes : {"\xff", "\xc0\xaf", "\xed\xa0\x80", "\xe2\x82", "\xf4\x90\x80\x80"}) {
    const std::string text = std::string("{\"skygraph\": 1,\n  \"name\": \"ab") + bytes +
                             "\",\n  \"nodes\": [{\"id\": \"loop\", \"type\": \"EpisodeLoop\"}]}";
    const LoadResult r = loadGraphText(text, "utf8.json", ".", test::registry());
    ASSERT_FALSE(r.ok());
    ASSERT_EQ(r.problems.size(), 1u) << formatProblems(r.problems);
    EXPECT_EQ(r.problems[0].format().substr(0, 47),
              "utf8.json:2:14: malformed JSON: invalid UTF-8 i")
        << r.problems[0].format();
  }
  // Valid multi-byte text is kept as it is.
  const LoadResult ok = loadGraphText(
      "{\"skygraph\": 1, \"name\": \"Lab \xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\xa4\x96\",\n"
      " \"nodes\": [{\"id\": \"loop\", \"type\": \"EpisodeLoop\"}]}",
      "utf8.json", ".", test::registry());
  ASSERT_TRUE(ok.ok()) << formatProblems(ok.problems);
  EXPECT_EQ(ok.name, "Lab \xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\xa4\x96");
}

TEST(BadGraphFile, FormatVersionIsComparedAsTheWholeNumber) {
  for (const char* v : {"-4294967295", "4294967297", "0", "-1"}) {
    const std::string text = std::string("{\"skygraph\": ") + v +
                             ", \"nodes\": [{\"id\": \"loop\", \"type\": \"EpisodeLoop\"}]}";
    const LoadResult r = loadGraphText(text, "v.json", ".", test::registry());
    ASSERT_FALSE(r.ok()) << v;
    ASSERT_EQ(r.problems.size(), 1u) << formatProblems(r.problems);
    EXPECT_NE(r.problems[0].message.find(std::string("unknown format version ") + v),
              std::string::npos)
        << r.problems[0].format();
  }
}

using test::wideGraph;

TEST(BadGraphFile, AHundredThousandNodesLoadAndLinkRight) {
  // Timed in tests/bench/bench_load.cpp; here, that a graph this big is built right.
  const LoadResult r = loadGraphText(wideGraph(100000), "wide.json", ".", test::registry());
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  EXPECT_EQ(r.graph->modules().size(), 100001u);
  EXPECT_EQ(r.graph->links().size(), 100000u);
  EXPECT_EQ(r.graph->find("c99999")->typeName(), "Counter");
  EXPECT_EQ(r.graph->findPort("loop.control_step")->peers().size(), 100000u);
  // A duplicate far from the first is still found.
  std::string dup = wideGraph(1000);
  dup.insert(dup.find("], \"links\""), ",\n{\"id\": \"c3\", \"type\": \"Counter\"}");
  const LoadResult d = loadGraphText(dup, "dup.json", ".", test::registry());
  ASSERT_FALSE(d.ok());
  EXPECT_NE(formatProblems(d.problems).find("duplicate node id 'c3'"), std::string::npos);
}

// Composites C0 .. C<depth-1>, each instantiating the next twice: 2^depth counters.
std::string doublingComposites(int depth) {
  std::string comps;
  for (int i = 0; i < depth; ++i) {
    const std::string inner = i + 1 < depth ? "C" + std::to_string(i + 1) : "Counter";
    comps += std::string(i ? ", " : "") + "\"C" + std::to_string(i) +
             "\": {\"nodes\": [{\"id\": \"a\", \"type\": \"" + inner +
             "\"}, {\"id\": \"b\", \"type\": \"" + inner + "\"}]}";
  }
  return "{\"skygraph\": 1, \"composites\": {" + comps +
         "},\n \"nodes\": [{\"id\": \"loop\", \"type\": \"EpisodeLoop\"}, {\"id\": \"x\", "
         "\"type\": \"C0\"}]}";
}

TEST(BadGraphFile, NestedCompositesStopAtTheModuleLimit) {
  EXPECT_EQ(LoadOptions{}.max_modules, 1000000);
  LoadOptions o;
  o.max_modules = 5000;
  // 2^24 modules from a few lines: refused after the limit, with one problem.
  const LoadResult r = loadGraphText(doublingComposites(24), "bomb.json", ".", test::registry(), o);
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.problems.size(), 1u) << formatProblems(r.problems);
  EXPECT_NE(r.problems[0].message.find("the graph has more than 5000 modules once its composites "
                                       "are expanded (the limit; raise it with --max-modules)"),
            std::string::npos)
      << r.problems[0].format();
  // Under the limit it loads.
  const LoadResult small =
      loadGraphText(doublingComposites(10), "ok.json", ".", test::registry(), o);
  ASSERT_TRUE(small.ok()) << formatProblems(small.problems);
  EXPECT_EQ(small.graph->modules().size(), 1025u);
}

TEST(BadGraphFile, SetValuesObeyTheLimitsOfFiles) {
  LoadOptions o;
  o.sets = {{"slip", std::string(6000, '[') + std::string(6000, ']')}};
  const fs::path chain = test::sourceDir() / "graphs/tutorial/chain_walk.json";
  LoadResult r = loadGraphFile(chain, test::registry(), o);
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.problems.size(), 1u) << formatProblems(r.problems);
  EXPECT_EQ(r.problems[0].message, "--set slip: nested too deep (more than 64 levels)");
  o.sets = {{"slip", "ab\xff"}};
  r = loadGraphFile(chain, test::registry(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(formatProblems(r.problems).find("--set slip: the value is not valid UTF-8"),
            std::string::npos)
      << formatProblems(r.problems);
}

TEST(BadGraphCli, ControlCharactersFromFilesAreEscapedInMessages) {
  const fs::path dir = test::freshDir("bad-graph-escape");
  const fs::path file = dir / "esc.json";
  std::ofstream(file)
      << "{\"skygraph\": 1, \"nodes\": [{\"id\": \"loop\", \"type\": \"EpisodeLoop\"},\n"
         " {\"id\": \"x\", \"type\": \"\\u001b]0;owned\\u0007\\u001b[2J\\u009b31m\"}]}";
  const CliResult r = runCli({"validate", file.string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\x07'), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("\xc2\x9b"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown node type '\\x1b]0;owned\\x07\\x1b[2J\\u009b31m'"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace skygraph
