// Tests of lpv/core/internal/json_text.h and of every loader's protection
// (issue 24 item 4): documents nested 100000 deep crashed `lpv validate` and
// `lpv certify` (stack overflow in the JSON library, also while an error
// message dumped the whole value), and 22 of 5000 fuzzed mutants did too.
//  - JsonDepth counts outside strings, honours escapes, and stops counting;
//  - each loader (problem, gain table, campaign, nonlinear plant) refuses a
//    deep document with an InputError naming the limit;
//  - error messages quote at most 200 characters of a value;
//  - 3000 mutants of the repository's own files (byte flips, inserted
//    brackets and quotes, truncations, duplicated spans) raise nothing but
//    InputError (in the sanitizer build also no memory error).
#include "lpv/core/internal/json_text.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "lpv/campaign/campaign.h"
#include "lpv/core/error.h"
#include "lpv/falsify/nonlinear_problem_file.h"
#include "lpv/model/problem_file.h"
#include "lpv/schedule/gain_table.h"

namespace lpv {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(JsonTextTest, DepthIsCountedOutsideStrings) {
  EXPECT_EQ(internal::JsonDepth("{}"), 1);
  EXPECT_EQ(internal::JsonDepth(R"({"a": [[1], {"b": []}]})"), 4);
  EXPECT_EQ(internal::JsonDepth(R"({"a": "[[[[[[["})"), 1);
  EXPECT_EQ(internal::JsonDepth(R"({"a": "\"[[[[", "b": [1]})"), 2);  // an escaped quote does not end the string
  EXPECT_EQ(internal::JsonDepth(std::string(1000000, '[')), internal::kMaxJsonDepth + 1);  // stops counting
}

TEST(JsonTextTest, EveryLoaderRefusesADeepDocument) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  // A valid problem whose free-form "reference" is 100000 deep.
  std::string reference;
  for (int i = 0; i < 100000; ++i) reference += R"({"a": )";
  reference += "1";
  reference += std::string(100000, '}');
  const std::string valid_but_deep = R"({"format": "lpv-problem/1", "name": "deep", "A": [[-1]], "reference": )" +
                                     reference + "}";
  auto expect_refused = [](const std::function<void()>& load, const char* what) {
    try {
      load();
      ADD_FAILURE() << what << ": no exception";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("nested deeper than 64"), std::string::npos) << what << ": " << e.what();
    }
  };
  expect_refused([&] { ParseProblem(deep, "deep.json"); }, "problem");
  expect_refused([&] { ParseProblem(valid_but_deep, "reference.json"); }, "problem with a deep reference");
  expect_refused([&] { GainTable::FromJson(deep, "deep.json"); }, "gain table");
  expect_refused([&] { ParseCampaign(deep, "deep.json", "."); }, "campaign");
  expect_refused([&] { ParseNonlinearProblem(deep, "deep.json"); }, "nonlinear plant");
  EXPECT_FALSE(IsNonlinearProblemText(deep));
  expect_refused([&] { internal::ParseJsonText(deep, "deep.json"); }, "results");
}

TEST(JsonTextTest, EveryLoaderRefusesDuplicateKeysNamingThePath) {
  // RFC 8259 leaves a repeated key's meaning open and nlohmann keeps the last
  // value: only lpv-problem/1 refused them. Every loader reads its text
  // through ParseJsonText / ParseOrderedJsonText, which refuse them with the
  // same message, naming the path.
  auto expect_refused = [](const std::function<void()>& load, const std::string& expected, const char* what) {
    try {
      load();
      ADD_FAILURE() << what << ": no exception";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << what << ": " << e.what();
    }
  };
  expect_refused([] { ParseProblem(R"({"format": "lpv-problem/1", "A": [[-1]], "A": [[-2]]})", "p.json"); },
                 "p.json: A: duplicate key in a JSON object (got \"A\")", "problem");
  expect_refused([] { GainTable::FromJson(R"({"format": "lpv-gain-table/1", "grid": [{"name": "a", "name": "b"}]})",
                                          "t.json"); },
                 "t.json: grid[0].name: duplicate key in a JSON object (got \"name\")", "gain table");
  expect_refused([] { ParseCampaign(R"({"format": "lpv-campaign/1", "name": "a", "name": "b"})", "c.json", "."); },
                 "c.json: name: duplicate key in a JSON object (got \"name\")", "campaign");
  expect_refused([] { ParseNonlinearProblem(R"({"format": "lpv-nonlinear/1", "states": ["x"], "states": ["y"]})",
                                            "n.json"); },
                 "n.json: states: duplicate key in a JSON object (got \"states\")", "nonlinear plant");
  expect_refused([] { internal::ParseJsonText(R"({"runs": [{"index": 0, "index": 1}]})", "r.json"); },
                 "r.json: runs[0].index: duplicate key in a JSON object (got \"index\")", "results / evidence");
  expect_refused([] { internal::ParseJsonText(R"({"a": [1, {"b": 1e999}]})", "r.json"); },
                 "r.json: a[1].b: number is out of the range of a double (not finite) (got 1e999)", "overflow");
  // Equal keys in different objects are not duplicates.
  EXPECT_NO_THROW(internal::ParseJsonText(R"({"a": {"k": 1}, "b": {"k": 2}, "c": [{"k": 1}, {"k": 2}]})", "r.json"));
}

TEST(JsonTextTest, MessagesQuoteABoundedPartOfAValue) {
  const std::string huge(100000, 'x');
  const std::string message = InputErrorMessage("file.json", "field", "is wrong", huge);
  EXPECT_LT(message.size(), 400u);
  EXPECT_NE(message.find("(100000 characters)"), std::string::npos);
  nlohmann::json wide = nlohmann::json::array();
  for (int i = 0; i < 10000; ++i) wide.push_back(i);
  EXPECT_LE(internal::QuoteJson(wide).size(), 120u);
  // A problem file whose bad matrix is a 10000-entry row: the message quotes
  // a short prefix of it, not the row.
  std::string row = "[";
  for (int i = 0; i < 10000; ++i) row += (i ? ", " : "") + std::to_string(i);
  row += "]";
  try {
    ParseProblem(R"({"format": "lpv-problem/1", "name": "x", "A": )" + row + "}", "wide.json");
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_LT(std::string(e.what()).size(), 600u) << e.what();
  }
}

// Mutations of a valid document: the loaders may refuse, never crash.
std::string Mutate(const std::string& text, std::mt19937& rng) {
  std::string s = text;
  std::uniform_int_distribution<std::size_t> at(0, s.empty() ? 0 : s.size() - 1);
  const std::string alphabet = "[]{}\",:0123456789.eE+-tfn \\u";
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  std::uniform_int_distribution<int> kind(0, 5);
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t i = at(rng) % s.size();
    switch (kind(rng)) {
      case 0:
        s[i] = alphabet[pick(rng)];
        break;
      case 1:
        s.insert(i, 1, alphabet[pick(rng)]);
        break;
      case 2:
        s.erase(i, 1 + rng() % 8);
        break;
      case 3:
        s = s.substr(0, i);  // truncated
        break;
      case 4:
        s.insert(i, std::string(1 + rng() % 200, rng() % 2 ? '[' : '{'));
        break;
      default: {
        const std::size_t len = 1 + rng() % 40;
        s.insert(i, s.substr(at(rng) % s.size(), len));  // a duplicated span
        break;
      }
    }
  }
  return s;
}

TEST(JsonTextTest, MutantsOfTheRepositoryFilesRaiseOnlyInputErrors) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(std::string(LPV_SOURCE_DIR) + "/problems")) {
    if (entry.path().extension() == ".json") files.push_back(entry.path().string());
  }
  ASSERT_GE(files.size(), 10u);
  std::mt19937 rng(24);
  int refused = 0, accepted = 0;
  for (int k = 0; k < 3000; ++k) {
    const std::string& path = files[static_cast<std::size_t>(k) % files.size()];
    const std::string text = Mutate(ReadAll(path), rng);
    try {
      if (path.find("campaign") != std::string::npos) {
        ParseCampaign(text, "mutant", std::filesystem::path(path).parent_path().string());
      } else if (path.find("table") != std::string::npos) {
        GainTable::FromJson(text, "mutant");
      } else if (IsNonlinearProblemText(text)) {
        ParseNonlinearProblem(text, "mutant");
      } else {
        ParseProblem(text, "mutant");
      }
      ++accepted;
    } catch (const InputError& e) {
      ++refused;
      EXPECT_LT(std::string(e.what()).size(), 2000u) << path;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "mutant " << k << " of " << path << ": " << typeid(e).name() << ": " << e.what();
    }
  }
  EXPECT_GT(refused, 1000);
  EXPECT_EQ(refused + accepted, 3000);
}

}  // namespace
}  // namespace lpv
