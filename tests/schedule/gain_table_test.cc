#include "tests/support/input_error_of.h"
#include "lpv/schedule/gain_table.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "lpv/core/error.h"

namespace lpv {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Grid 3 x 2 (6 nodes), n = 2 states, m = 3 inputs, p = 1 reference; entries
// are random doubles with full 53-bit mantissas (round-trip stress).
struct TableParts {
  std::string name = "pitch";
  int version = 3;
  RectilinearGrid grid{{{"mach", "1", {0.3, 0.55, 0.8}}, {"alt", "m", {0.0, 5000.0}}}};
  SignalList states{{{"q", "rad/s"}, {"theta", "rad"}}};
  SignalList inputs{{{"elev", "rad"}, {"flap", "rad"}, {"thr", "1"}}};
  SignalList references{{{"theta_cmd", "rad"}}};
  std::vector<GainNode> nodes;

  TableParts() {
    std::mt19937_64 engine(42);
    std::uniform_real_distribution<double> dist(-3.0, 3.0);
    auto random = [&] { return dist(engine) * std::pow(10.0, dist(engine)); };
    for (std::size_t k = 0; k < grid.size(); ++k) {
      GainNode node;
      node.K = Eigen::MatrixXd::NullaryExpr(3, 2, random);
      node.Kr = Eigen::MatrixXd::NullaryExpr(3, 1, random);
      node.x_trim = Eigen::VectorXd::NullaryExpr(2, random);
      node.u_trim = Eigen::VectorXd::NullaryExpr(3, random);
      nodes.push_back(node);
    }
  }
  GainTable Build() const {
    return GainTable(name, version, grid, states, inputs, references, nodes);
  }
};

// The message of the InputError thrown by f ("" when nothing is thrown).
std::string ErrorOf(const std::function<void()>& f) { return testing_support::InputErrorOf(f); }

TEST(GainTableTest, BuildsAndPacksNodes) {
  const TableParts parts;
  const GainTable table = parts.Build();
  EXPECT_EQ(table.n_states(), 2u);
  EXPECT_EQ(table.n_inputs(), 3u);
  EXPECT_EQ(table.n_references(), 1u);
  ASSERT_EQ(table.packed_stride(), 3u * 2 + 3 * 1 + 2 + 3);
  for (std::size_t k = 0; k < parts.nodes.size(); ++k) {
    const GainNode& node = parts.nodes[k];
    const double* packed = table.packed_node(k);
    EXPECT_EQ(packed[0], node.K(0, 0));
    EXPECT_EQ(packed[1], node.K(0, 1));  // row-major
    EXPECT_EQ(packed[2], node.K(1, 0));
    EXPECT_EQ(packed[6], node.Kr(0, 0));
    EXPECT_EQ(packed[8], node.Kr(2, 0));
    EXPECT_EQ(packed[9], node.x_trim[0]);
    EXPECT_EQ(packed[10], node.x_trim[1]);
    EXPECT_EQ(packed[11], node.u_trim[0]);
    EXPECT_EQ(packed[13], node.u_trim[2]);
  }
}

TEST(GainTableTest, RejectsWrongNodeCount) {
  TableParts parts;
  parts.nodes.pop_back();
  EXPECT_THAT(ErrorOf([&] { parts.Build(); }),
              AllOf(HasSubstr("gain table 'pitch' v3"), HasSubstr("nodes"), HasSubstr("(6)"),
                    HasSubstr("got 5 nodes")));
}

TEST(GainTableTest, RejectsWrongSizes) {
  {
    TableParts parts;
    parts.nodes[3].K = Eigen::MatrixXd::Zero(2, 3);
    EXPECT_THAT(ErrorOf([&] { parts.Build(); }),
                AllOf(HasSubstr("nodes[3].K"), HasSubstr("must be 3x2"), HasSubstr("got 2x3")));
  }
  {
    TableParts parts;
    parts.nodes[1].Kr = Eigen::MatrixXd::Zero(3, 2);
    EXPECT_THAT(ErrorOf([&] { parts.Build(); }),
                AllOf(HasSubstr("nodes[1].Kr"), HasSubstr("must be 3x1"), HasSubstr("got 3x2")));
  }
  {
    TableParts parts;
    parts.nodes[0].x_trim = Eigen::VectorXd::Zero(3);
    EXPECT_THAT(ErrorOf([&] { parts.Build(); }),
                AllOf(HasSubstr("nodes[0].x_trim"), HasSubstr("got 3 entries")));
  }
  {
    TableParts parts;
    parts.nodes[5].u_trim = Eigen::VectorXd::Zero(1);
    EXPECT_THAT(ErrorOf([&] { parts.Build(); }),
                AllOf(HasSubstr("nodes[5].u_trim"), HasSubstr("got 1 entries")));
  }
}

TEST(GainTableTest, RejectsNonFiniteEntries) {
  {
    TableParts parts;
    parts.nodes[2].K(1, 0) = kNaN;
    EXPECT_THAT(ErrorOf([&] { parts.Build(); }),
                AllOf(HasSubstr("nodes[2].K[1][0]"), HasSubstr("not finite"), HasSubstr("NaN")));
  }
  {
    TableParts parts;
    parts.nodes[4].u_trim[2] = -std::numeric_limits<double>::infinity();
    EXPECT_THAT(ErrorOf([&] { parts.Build(); }),
                AllOf(HasSubstr("nodes[4].u_trim[2]"), HasSubstr("-inf")));
  }
  {
    // A table that could not be loaded back is not built either.
    TableParts parts;
    parts.nodes[1].K(0, 1) = -2e100;
    EXPECT_THAT(ErrorOf([&] { parts.Build(); }),
                AllOf(HasSubstr("nodes[1].K[0][1]"), HasSubstr("magnitude above 1e+100"), HasSubstr("-2e+100")));
  }
}

TEST(GainTableTest, RejectsBadVersionAndEmptySignals) {
  {
    TableParts parts;
    parts.version = 0;
    EXPECT_THAT(ErrorOf([&] { parts.Build(); }),
                AllOf(HasSubstr("version"), HasSubstr(">= 1"), HasSubstr("got 0")));
  }
  {
    TableParts parts;
    parts.inputs = SignalList();
    EXPECT_THAT(ErrorOf([&] { parts.Build(); }), HasSubstr("inputs"));
  }
  {
    TableParts parts;
    parts.states = SignalList();
    EXPECT_THAT(ErrorOf([&] { parts.Build(); }), HasSubstr("states"));
  }
}

void ExpectBitIdentical(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::memcmp(&a.data()[i], &b.data()[i], sizeof(double)), 0)
        << a.data()[i] << " vs " << b.data()[i];
  }
}

TEST(GainTableTest, JsonRoundTripIsBitExact) {
  TableParts parts;
  parts.nodes[0].K(0, 0) = -0.0;                // sign of zero survives
  parts.nodes[0].K(0, 1) = 5e-324;              // smallest subnormal
  parts.nodes[0].K(1, 0) = 1e100;               // the largest magnitude allowed (input_limits.h)
  parts.nodes[0].K(1, 1) = 0.1 + 0.2;           // not the shortest "0.3"
  const GainTable table = parts.Build();
  const std::string path = ::testing::TempDir() + "gain_table_round_trip.json";
  table.Save(path);
  const GainTable loaded = GainTable::Load(path);
  std::remove(path.c_str());

  EXPECT_EQ(loaded.name(), table.name());
  EXPECT_EQ(loaded.version(), table.version());
  EXPECT_TRUE(loaded.grid() == table.grid());
  EXPECT_TRUE(loaded.states() == table.states());
  EXPECT_TRUE(loaded.inputs() == table.inputs());
  EXPECT_TRUE(loaded.references() == table.references());
  ASSERT_EQ(loaded.nodes().size(), table.nodes().size());
  for (std::size_t k = 0; k < table.nodes().size(); ++k) {
    ExpectBitIdentical(loaded.node(k).K, table.node(k).K);
    ExpectBitIdentical(loaded.node(k).Kr, table.node(k).Kr);
    ExpectBitIdentical(loaded.node(k).x_trim, table.node(k).x_trim);
    ExpectBitIdentical(loaded.node(k).u_trim, table.node(k).u_trim);
  }
  EXPECT_TRUE(std::signbit(loaded.node(0).K(0, 0)));
  // Text round trip is a fixed point.
  EXPECT_EQ(GainTable::FromJson(table.ToJson()).ToJson(), table.ToJson());
}

TEST(GainTableTest, RoundTripWithoutReferences) {
  TableParts parts;
  parts.references = SignalList();
  for (GainNode& node : parts.nodes) node.Kr = Eigen::MatrixXd::Zero(3, 0);
  const GainTable table = parts.Build();
  const GainTable loaded = GainTable::FromJson(table.ToJson());
  EXPECT_EQ(loaded.n_references(), 0u);
  EXPECT_EQ(loaded.node(0).Kr.rows(), 3);
  EXPECT_EQ(loaded.node(0).Kr.cols(), 0);
}

// Edits the valid JSON of a table and returns the FromJson error message.
std::string ErrorAfterEdit(const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json document = nlohmann::json::parse(TableParts().Build().ToJson());
  edit(document);
  const std::string text = document.dump();
  return ErrorOf([&] { GainTable::FromJson(text, "table.json"); });
}

TEST(GainTableTest, MalformedJsonNamesTheField) {
  EXPECT_THAT(ErrorOf([] { GainTable::FromJson("{\"format\": ", "table.json"); }),
              AllOf(HasSubstr("table.json"), HasSubstr("invalid JSON")));
  EXPECT_THAT(ErrorOf([] { GainTable::FromJson("[1, 2]", "table.json"); }),
              AllOf(HasSubstr("expected a JSON object"), HasSubstr("array")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d.erase("nodes"); }),
              AllOf(HasSubstr("table.json"), HasSubstr("nodes"), HasSubstr("missing field")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["nodes"][2].erase("x_trim"); }),
              AllOf(HasSubstr("nodes[2].x_trim"), HasSubstr("missing field")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["format"] = "lpv-gain-table/2"; }),
              AllOf(HasSubstr("format"), HasSubstr("unsupported"), HasSubstr("lpv-gain-table/2")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["format"] = 1; }),
              AllOf(HasSubstr("format"), HasSubstr("expected a string"), HasSubstr("number")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["version"] = "3"; }),
              AllOf(HasSubstr("version"), HasSubstr("expected an integer")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["version"] = 1.5; }),
              AllOf(HasSubstr("version"), HasSubstr("expected an integer")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["version"] = 0; }),
              AllOf(HasSubstr("version"), HasSubstr("got 0")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["nodes"][1]["K"][0][1] = "x"; }),
              AllOf(HasSubstr("nodes[1].K[0][1]"), HasSubstr("expected a number"),
                    HasSubstr("string")));
  // Magnitudes above 1e100 (lpv/core/input_limits.h) are refused at load,
  // naming the field; 1e100 itself loads.
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["nodes"][2]["K"][0][1] = 3e200; }),
              AllOf(HasSubstr("table.json: nodes[2].K[0][1]"), HasSubstr("magnitude above 1e+100"),
                    HasSubstr("3e+200")));
  EXPECT_EQ(ErrorAfterEdit([](nlohmann::json& d) { d["nodes"][2]["K"][0][1] = 1e100; }), "<no error>");
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["nodes"][1]["K"][1] = {1.0}; }),
              AllOf(HasSubstr("nodes[1].K[1]"), HasSubstr("ragged")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["nodes"][0]["u_trim"] = 2.0; }),
              AllOf(HasSubstr("nodes[0].u_trim"), HasSubstr("expected an array")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["grid"][1]["points"] = {0.0, 0.0}; }),
              AllOf(HasSubstr("table.json: grid"), HasSubstr("axes[1].points[1]"),
                    HasSubstr("strictly increasing")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["states"][0].erase("unit"); }),
              AllOf(HasSubstr("states[0].unit"), HasSubstr("missing field")));
  // Constructor validation errors from a file name the file too.
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["nodes"].erase(0); }),
              AllOf(HasSubstr("table.json"), HasSubstr("nodes"), HasSubstr("got 5 nodes")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["nodes"][4]["Kr"] = {{1.0}, {2.0}}; }),
              AllOf(HasSubstr("table.json"), HasSubstr("nodes[4].Kr"), HasSubstr("got 2x1")));
}

TEST(GainTableTest, VersionIsAnIntegerAsEveryLoaderReadsOne) {
  // 2.0 is an integer (as for the campaign's seed and JSON Schema's
  // "integer"); 2.5 and "2" are not.
  const std::string text = [] {
    nlohmann::json d = nlohmann::json::parse(TableParts().Build().ToJson());
    d["version"] = 2.0;
    return d.dump();
  }();
  ASSERT_NE(text.find("\"version\":2.0"), std::string::npos) << text;
  EXPECT_EQ(ErrorOf([&] { EXPECT_EQ(GainTable::FromJson(text, "table.json").version(), 2); }), "<no error>");
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["version"] = 2.5; }),
              HasSubstr("table.json: version: expected an integer in 1..2147483647 (got 2.5)"));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["version"] = "2"; }),
              HasSubstr("table.json: version: expected an integer in 1..2147483647, not a string (got \"2\")"));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["version"] = 3e9; }),
              HasSubstr("table.json: version: expected an integer in 1..2147483647 (got 3000000000.0)"));
}

TEST(GainTableTest, DuplicateKeysAreRefused) {
  // nlohmann keeps the last of two equal keys: the first value would be
  // dropped without a word.
  const std::string text = TableParts().Build().ToJson();
  const std::size_t node = text.find("\"K\":");
  ASSERT_NE(node, std::string::npos);
  const std::string twice = text.substr(0, node) + "\"K\": [[9, 9]], " + text.substr(node);
  EXPECT_THAT(ErrorOf([&] { GainTable::FromJson(twice, "table.json"); }),
              HasSubstr("table.json: nodes[0].K: duplicate key in a JSON object (got \"K\")"));
  const std::size_t open = text.find('{');
  EXPECT_THAT(ErrorOf([&] { GainTable::FromJson(text.substr(0, open + 1) + "\"version\": 7," + text.substr(open + 1),
                                                "table.json"); }),
              HasSubstr("table.json: version: duplicate key in a JSON object (got \"version\")"));
}

TEST(GainTableTest, UnknownKeysAreRejectedAtEveryLevel) {
  // A misspelt key must not be ignored: the message names the path of the key
  // and the key itself, and lists the allowed keys.
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["nodes"][2]["x_trm"] = {0.0, 0.0}; }),
              AllOf(HasSubstr("table.json: nodes[2].x_trm: unknown key"),
                    HasSubstr("allowed: K, Kr, u_trim, x_trim"), HasSubstr("got \"x_trm\"")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["refrences"] = nlohmann::json::array(); }),
              AllOf(HasSubstr("table.json: refrences: unknown key"),
                    HasSubstr("got \"refrences\"")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["grid"][1]["unts"] = "m"; }),
              AllOf(HasSubstr("table.json: grid[1].unts: unknown key"),
                    HasSubstr("allowed: name, points, unit")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["states"][1]["sign"] = -1; }),
              AllOf(HasSubstr("table.json: states[1].sign: unknown key"),
                    HasSubstr("allowed: name, unit")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["inputs"][0]["Unit"] = "rad"; }),
              HasSubstr("table.json: inputs[0].Unit: unknown key"));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["references"][0]["nam"] = "x"; }),
              HasSubstr("table.json: references[0].nam: unknown key"));
  // Elements that are not objects are a type error naming the element.
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["nodes"][3] = 1.0; }),
              AllOf(HasSubstr("table.json: nodes[3]: expected an object"), HasSubstr("number")));
  EXPECT_THAT(ErrorAfterEdit([](nlohmann::json& d) { d["states"][0] = "q"; }),
              AllOf(HasSubstr("table.json: states[0]: expected an object"), HasSubstr("string")));
  // The unedited document is still accepted (the allowed lists are complete).
  EXPECT_EQ(ErrorAfterEdit([](nlohmann::json&) {}), "<no error>");
}

TEST(GainTableTest, LoadOfADirectoryOrAnEmptyFileSaysSo) {
  // A directory opens as a stream that reads as empty; the message must say
  // that the path is not a regular file, not "invalid JSON".
  const std::string dir = ::testing::TempDir();
  const std::string dir_error = ErrorOf([&] { GainTable::Load(dir); });
  EXPECT_THAT(dir_error, AllOf(HasSubstr(dir), HasSubstr("not a regular file"),
                               HasSubstr("directory")));
  EXPECT_THAT(dir_error, ::testing::Not(HasSubstr("JSON")));

  // One file name per test (CTest runs each test in its own process).
  const std::string empty = ::testing::TempDir() + "lpv_gain_table_load_empty_test.json";
  std::FILE* file = std::fopen(empty.c_str(), "w");
  ASSERT_NE(file, nullptr);
  std::fclose(file);
  EXPECT_THAT(ErrorOf([&] { GainTable::Load(empty); }),
              AllOf(HasSubstr(empty), HasSubstr("gain table file is empty")));
  std::remove(empty.c_str());
}

TEST(GainTableTest, LoadOfMissingFileNamesThePath) {
  const std::string path = ::testing::TempDir() + "no_such_dir_lpv/absent_table.json";
  EXPECT_THAT(ErrorOf([&] { GainTable::Load(path); }),
              AllOf(HasSubstr(path), HasSubstr("cannot open")));
  EXPECT_THAT(ErrorOf([&] { TableParts().Build().Save(path); }),
              AllOf(HasSubstr(path), HasSubstr("cannot open")));
}

}  // namespace
}  // namespace lpv
