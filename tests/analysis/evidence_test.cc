// Evidence packages (lpv/analysis/evidence.h, `lpv certify --evidence`,
// `lpv verify`): a package written by certify re-verifies without solving,
// its checksums agree with sha256sum, and every kind of tampering is caught:
// a changed input file (checksum mismatch) and a changed certificate (the
// re-check fails) both exit 3 (one contract: non-zero whenever a package
// does not check out), a package directory that already holds files is
// refused, and infeasible verdicts are re-checked like feasible ones.
#include "lpv/analysis/evidence.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "lpv/core/build_info.h"
#include "lpv/core/error.h"
#include "lpv/core/sha256.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

using ::lpv::testing_support::ProblemPath;
using ::lpv::testing_support::ReadTextFile;
using ::lpv::testing_support::RunLpv;
using ::lpv::testing_support::ScratchPath;

std::string FreshDir(const std::string& name) {
  const std::string dir = ScratchPath(name);
  std::filesystem::remove_all(dir);
  return dir;
}

// `lpv verify DIR --json`; the exit status must agree with "verified": 0
// when the package checks out, 3 when it does not.
nlohmann::json VerifyJson(const std::string& dir) {
  const auto r = RunLpv("verify " + dir + " --json");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(r.status, j.at("verified").get<bool>() ? 0 : 3) << r.err << r.out;
  return j;
}

TEST(EvidenceTest, FilePackageReverifiesAndRecordsChecksums) {
  for (const char* lyapunov : {"constant", "affine"}) {
    const std::string dir = FreshDir(std::string("ev_file_") + lyapunov);
    const auto c = RunLpv("certify " + ProblemPath("affine_two_parameter.json") + " --lyapunov " + lyapunov +
                          " --evidence " + dir + " --json");
    ASSERT_EQ(c.status, 0) << c.err;
    const nlohmann::json certified = nlohmann::json::parse(c.out);
    ASSERT_EQ(certified["verdict"], "feasible");
    const nlohmann::json v = VerifyJson(dir);
    EXPECT_TRUE(v["verified"].get<bool>()) << v.dump();
    // The same refinement on the same data: the same margin, up to the
    // rounding of the normalisation P / p_max when the certificate's bound on
    // P was above 1 (the verification's own tolerance is 1e-9 relative).
    EXPECT_NEAR(v["margin"].get<double>(), certified["margin"].get<double>(),
                1e-12 * certified["margin"].get<double>());
    // The copied model is byte-identical and its digest is the recorded one.
    const std::string copy = ReadTextFile(dir + "/model.json");
    EXPECT_EQ(copy, ReadTextFile(ProblemPath("affine_two_parameter.json")));
    const nlohmann::json doc = nlohmann::json::parse(ReadTextFile(dir + "/evidence.json"));
    EXPECT_EQ(doc["files"][0]["sha256"], Sha256Hex(copy));
    EXPECT_EQ(doc["format"], "lpv-evidence/1");
    EXPECT_TRUE(doc["versions"].contains("ipopt"));
    EXPECT_EQ(doc["versions"].value("instruction_set", ""), std::string(InstructionSet()));
    EXPECT_EQ(doc["settings"]["lyapunov"], lyapunov);
    EXPECT_EQ(doc["settings"]["solver"].get<std::string>().rfind("ipopt", 0), 0u) << doc["settings"].dump();
  }
}

TEST(EvidenceTest, PackageNamesTheBackendThatRanAndBothVersions) {
  const std::string dir = FreshDir("ev_csdp");
  ASSERT_EQ(RunLpv("certify " + ProblemPath("spring.json") + " --solver csdp --evidence " + dir).status, 0);
  EXPECT_TRUE(VerifyJson(dir)["verified"].get<bool>());
  const nlohmann::json doc = nlohmann::json::parse(ReadTextFile(dir + "/evidence.json"));
  EXPECT_EQ(doc["settings"]["solver"], "csdp");
  // Both backends' versions are known on the supported (Debian) build: Ipopt's
  // from pkg-config, CSDP's from dpkg (lpv/CMakeLists.txt).
  for (const char* backend : {"ipopt", "csdp"}) {
    ASSERT_TRUE(doc["versions"].contains(backend)) << doc["versions"].dump();
    EXPECT_NE(doc["versions"][backend].get<std::string>(), "") << backend;
    EXPECT_NE(doc["versions"][backend].get<std::string>(), "unknown") << backend;
  }
}

TEST(EvidenceTest, LessonAndPolytopePackagesReverify) {
  const std::string lesson = FreshDir("ev_lesson");
  ASSERT_EQ(RunLpv("certify lesson --no-search --lyapunov affine --evidence " + lesson).status, 0);
  const nlohmann::json v = VerifyJson(lesson);
  EXPECT_TRUE(v["verified"].get<bool>()) << v.dump();
  EXPECT_EQ(v["subject"], "lesson");
  const std::string poly = FreshDir("ev_poly");
  ASSERT_EQ(RunLpv("certify " + ProblemPath("catalog/feasp_polytope.json") + " --evidence " + poly).status, 0);
  EXPECT_TRUE(VerifyJson(poly)["verified"].get<bool>());
  // A model with a gain table: both files are copied and checksummed.
  const std::string table = FreshDir("ev_table");
  ASSERT_EQ(RunLpv("certify " + ProblemPath("gridded_pitch_axis.json") + " --table " +
                   ProblemPath("gridded_pitch_axis_table.json") + " --evidence " + table).status, 0);
  const nlohmann::json t = VerifyJson(table);
  EXPECT_TRUE(t["verified"].get<bool>()) << t.dump();
  EXPECT_EQ(t["files"].size(), 2u);
  // A parameter-dependent P on a polytope: the Polya coefficients re-checked.
  const std::string polya = FreshDir("ev_polya");
  ASSERT_EQ(RunLpv("certify " + ProblemPath("polytope_two_vertex.json") + " --lyapunov affine --polya 1 --evidence " +
                   polya).status, 0);
  const nlohmann::json p = VerifyJson(polya);
  EXPECT_TRUE(p["verified"].get<bool>()) << p.dump();
  EXPECT_NE(p["summary"].get<std::string>().find("Polya"), std::string::npos);
}

// An infeasible verdict is re-checked too: its certificate against the
// feasibility form rebuilt from the copied model at the recorded samples.
TEST(EvidenceTest, InfeasibleVerdictsAreRecheckedAndTamperingIsCaught) {
  // A polytope (constant P) and a box whose affine P takes k constant
  // (unbounded rate): both have no common quadratic Lyapunov function.
  for (const char* model : {"polytope_two_vertex.json", "catalog/interval_stiffness_oscillator.json"}) {
    const std::string dir = FreshDir("ev_none");
    const auto c = RunLpv("certify " + ProblemPath(model) + " --evidence " + dir + " --json");
    ASSERT_EQ(c.status, 0) << c.err;
    const nlohmann::json certified = nlohmann::json::parse(c.out);
    ASSERT_EQ(certified["verdict"], "infeasible") << model;
    ASSERT_TRUE(certified.contains("infeasibility_certificate")) << model;
    const nlohmann::json v = VerifyJson(dir);
    EXPECT_TRUE(v["verified"].get<bool>()) << v.dump();
    EXPECT_EQ(v["recorded_verdict"], "infeasible");
    EXPECT_EQ(v["infeasibility_radius"].get<double>(), certified["infeasibility_radius"].get<double>());
    EXPECT_GE(v["infeasibility_radius"].get<double>(), 1e10);  // kStabilityResolution
    const nlohmann::json original = nlohmann::json::parse(ReadTextFile(dir + "/evidence.json"));
    auto tampered = [&](const std::function<void(nlohmann::json&)>& edit) {
      nlohmann::json doc = original;
      edit(doc);
      std::ofstream(dir + "/evidence.json") << doc.dump(2);
      return VerifyJson(dir);
    };
    // Z replaced by identities: the theorem of alternatives excludes only
    // a small radius, far below the resolution of stability verdicts.
    const nlohmann::json identity = tampered([](nlohmann::json& doc) {
      for (auto& z : doc["result"]["infeasibility_certificate"]["Z"]) {
        for (std::size_t i = 0; i < z.size(); ++i) {
          for (std::size_t j = 0; j < z[i].size(); ++j) z[i][j] = i == j ? 1.0 : 0.0;
        }
      }
    });
    EXPECT_FALSE(identity["verified"].get<bool>()) << identity.dump();
    EXPECT_NE(identity["summary"].get<std::string>().find("does not exclude"), std::string::npos) << identity.dump();
    // One block fewer: it no longer fits the rebuilt LMI.
    EXPECT_FALSE(tampered([](nlohmann::json& doc) {
      doc["result"]["infeasibility_certificate"]["Z"].erase(0);
    })["verified"].get<bool>());
    // A sample moved outside the set: a certificate there says nothing.
    EXPECT_FALSE(tampered([](nlohmann::json& doc) {
      auto& s = doc["samples"][0];
      s[0] = s[0].get<double>() + 100.0;
    })["verified"].get<bool>());
    // An inflated radius.
    EXPECT_FALSE(tampered([](nlohmann::json& doc) {
      doc["result"]["infeasibility_radius"] = 10.0 * doc["result"]["infeasibility_radius"].get<double>();
    })["verified"].get<bool>());
    // A verdict with no certificate behind it does not check out.
    EXPECT_FALSE(tampered([](nlohmann::json& doc) { doc["result"]["verdict"] = "unknown"; })["verified"].get<bool>());
    std::ofstream(dir + "/evidence.json") << original.dump(2);
    EXPECT_TRUE(VerifyJson(dir)["verified"].get<bool>());
  }
}

TEST(EvidenceTest, TamperingIsDetected) {
  const std::string dir = FreshDir("ev_tamper");
  ASSERT_EQ(RunLpv("certify " + ProblemPath("spring.json") + " --evidence " + dir).status, 0);
  ASSERT_TRUE(VerifyJson(dir)["verified"].get<bool>());
  // A certificate that is not one: P negated.
  nlohmann::json doc = nlohmann::json::parse(ReadTextFile(dir + "/evidence.json"));
  for (auto& row : doc["result"]["certificate"]["P"][0]) {
    for (auto& x : row) x = -x.get<double>();
  }
  std::ofstream(dir + "/evidence.json") << doc.dump(2);
  EXPECT_FALSE(VerifyJson(dir)["verified"].get<bool>());
  const auto negated = RunLpv("verify " + dir);
  EXPECT_EQ(negated.status, 3);
  EXPECT_NE(negated.out.find("NOT verified"), std::string::npos) << negated.out;
  // A changed model file: checksum mismatch, not verified (exit 3, like a
  // failing certificate; 2 is kept for a package that cannot be read).
  std::ofstream(dir + "/model.json", std::ios::app) << " ";
  const auto r = RunLpv("verify " + dir);
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.out.find("checksum mismatch"), std::string::npos) << r.out;
  const nlohmann::json j = VerifyJson(dir);
  EXPECT_FALSE(j["verified"].get<bool>());
  EXPECT_NE(j["summary"].get<std::string>().find("checksum mismatch"), std::string::npos) << j.dump();
  EXPECT_THROW(ReadEvidence(dir), ChecksumMismatch);
  // A document that is not one: exit 2.
  std::ofstream(dir + "/evidence.json") << "{\"format\": \"lpv-evidence/1\"}";
  EXPECT_EQ(RunLpv("verify " + dir).status, 2);
  // A package is never overwritten; a missing one is an input error.
  EXPECT_EQ(RunLpv("certify " + ProblemPath("spring.json") + " --evidence " + dir).status, 2);
  EXPECT_EQ(RunLpv("verify " + FreshDir("ev_missing")).status, 2);
  EXPECT_THROW(ReadEvidence(FreshDir("ev_missing2")), InputError);
}

TEST(EvidenceTest, BasisFunctionPackagesReverifyAndTheFunctionsAreChecked) {
  const std::string dir = FreshDir("ev_basis");
  ASSERT_EQ(RunLpv("certify " + ProblemPath("inverse_mass_oscillator.json") +
                   " --lyapunov 'basis:1/q,q' --evidence " + dir).status, 0);
  ASSERT_TRUE(VerifyJson(dir)["verified"].get<bool>());
  nlohmann::json doc = nlohmann::json::parse(ReadTextFile(dir + "/evidence.json"));
  EXPECT_EQ(doc["result"]["certificate"]["functions"], nlohmann::json::array({"1/q", "q"}));
  // The same matrices with another function in place of 1/q are no
  // certificate.
  doc["result"]["certificate"]["functions"][0] = "1/q^2";
  std::ofstream(dir + "/evidence.json") << doc.dump(2);
  EXPECT_FALSE(VerifyJson(dir)["verified"].get<bool>());
}

// Replaces a copied file and its recorded digest together (a deliberate
// forgery the checksums cannot catch): the re-check itself must refuse it.
void Forge(const std::string& dir, const std::string& name, const std::string& bytes) {
  std::ofstream(dir + "/" + name) << bytes;
  nlohmann::json doc = nlohmann::json::parse(ReadTextFile(dir + "/evidence.json"));
  for (auto& f : doc["files"]) {
    if (f["name"] == name) f["sha256"] = Sha256Hex(bytes);
  }
  std::ofstream(dir + "/evidence.json") << doc.dump(2);
}

TEST(EvidenceTest, ForgedPackagesAreNotVerified) {
  // A multi-affine scalar model certified by vertex convexity ...
  const std::string affine = R"({"format": "lpv-problem/1", "name": "scalar",
    "parameters": [{"name": "rho", "min": -1, "max": 1}],
    "A": {"affine": {"1": [[-1]], "rho": [[0.5]]}}})";
  const std::string path = ScratchPath("ev_scalar.json");
  std::ofstream(path) << affine;
  const std::string dir = FreshDir("ev_forged");
  ASSERT_EQ(RunLpv("certify " + path + " --evidence " + dir).status, 0);
  ASSERT_TRUE(VerifyJson(dir)["verified"].get<bool>());
  // ... then A(rho) = 1 - 2 rho^2 put in its place: A = -1 at both corners,
  // +1 at rho = 0. The corners would pass; the guarantee does not apply.
  Forge(dir, "model.json", R"({"format": "lpv-problem/1", "name": "scalar",
    "parameters": [{"name": "rho", "min": -1, "max": 1}],
    "A": {"affine": {"1": [[1]], "rho*rho": [[-2]]}}})");
  EXPECT_FALSE(VerifyJson(dir)["verified"].get<bool>());
  // A recorded margin that is not the recomputed one.
  const std::string inflated = FreshDir("ev_margin");
  ASSERT_EQ(RunLpv("certify " + path + " --evidence " + inflated).status, 0);
  nlohmann::json doc = nlohmann::json::parse(ReadTextFile(inflated + "/evidence.json"));
  doc["result"]["margin"] = 2.0 * doc["result"]["margin"].get<double>();
  std::ofstream(inflated + "/evidence.json") << doc.dump(2);
  EXPECT_FALSE(VerifyJson(inflated)["verified"].get<bool>());
  // A box model claimed as a polytope.
  const std::string poly = FreshDir("ev_vertices");
  ASSERT_EQ(RunLpv("certify " + path + " --evidence " + poly).status, 0);
  doc = nlohmann::json::parse(ReadTextFile(poly + "/evidence.json"));
  doc["polytope_vertices"] = 1;
  std::ofstream(poly + "/evidence.json") << doc.dump(2);
  EXPECT_FALSE(VerifyJson(poly)["verified"].get<bool>());
}

TEST(EvidenceTest, MalformedDocumentsExitTwoNamingTheField) {
  // A well-formed package of a scalar model, then evidence.json edited: each
  // edit is malformed input (exit 2, the file, the field and the value
  // named), not an internal error (exit 1) and not a package that merely
  // fails its check (exit 3).
  const std::string model = ScratchPath("ev_malformed.json");
  std::ofstream(model) << R"({"format": "lpv-problem/1", "name": "scalar",
    "parameters": [{"name": "rho", "min": -1, "max": 1}],
    "A": {"affine": {"1": [[-1]], "rho": [[0.5]]}}})";
  const std::string dir = FreshDir("ev_malformed");
  ASSERT_EQ(RunLpv("certify " + model + " --evidence " + dir).status, 0);
  const std::string text = ReadTextFile(dir + "/evidence.json");
  const nlohmann::json original = nlohmann::json::parse(text);
  const auto verify_edited = [&](const std::string& edited) {
    std::ofstream(dir + "/evidence.json") << edited;
    const auto r = RunLpv("verify " + dir);
    std::ofstream(dir + "/evidence.json") << text;
    return r;
  };
  const auto verify_with = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json doc = original;
    edit(doc);
    return verify_edited(doc.dump(2));
  };
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](nlohmann::json& d) { d.erase("settings"); }, "evidence.json: settings: missing required key"},
      {[](nlohmann::json& d) { d["settings"] = 7; }, "evidence.json: settings: expected a JSON object"},
      {[](nlohmann::json& d) { d["settings"]["max_cells"] = "7"; },
       "evidence.json: settings.max_cells: expected an integer in 0..9007199254740992, not a string (got \"7\")"},
      {[](nlohmann::json& d) { d["settings"]["polya_order"] = 1.5; }, "settings.polya_order: expected an integer"},
      {[](nlohmann::json& d) { d["settings"]["margin_fraction"] = true; },
       "settings.margin_fraction: expected a number, not a boolean"},
      {[](nlohmann::json& d) { d["polytope_vertices"] = -1; },
       "evidence.json: polytope_vertices: expected an integer in 0..2147483647 (got -1)"},
      // The keys verify reads: they were exit 2, but "malformed evidence
      // document: [json.exception...]" named no field.
      {[](nlohmann::json& d) { d["files"][0]["name"] = 5; },
       "evidence.json: files[0].name: expected a string, not a number (got 5)"},
      {[](nlohmann::json& d) { d["subject"] = nullptr; }, "evidence.json: subject: expected a string, not null"},
      {[](nlohmann::json& d) { d["parameters"][0].erase("nominal"); },
       "evidence.json: parameters[0].nominal: missing required key"},
      {[](nlohmann::json& d) { d["result"]["margin"] = "0.1"; },
       "evidence.json: result.margin: expected a number, not a string (got \"0.1\")"},
  };
  for (const Case& c : cases) {
    const auto r = verify_with(c.edit);
    EXPECT_EQ(r.status, 2) << c.expected << "\n" << r.err << r.out;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  }
  // A key given twice (nlohmann would keep the last value).
  const std::size_t open = text.find('{');
  const auto twice = verify_edited(text.substr(0, open + 1) + "\"polytope_vertices\": 3, " + text.substr(open + 1));
  EXPECT_EQ(twice.status, 2) << twice.err;
  EXPECT_NE(
      twice.err.find("evidence.json: polytope_vertices: duplicate key in a JSON object (got \"polytope_vertices\")"),
      std::string::npos)
      << twice.err;
  // The unedited package still checks out.
  EXPECT_TRUE(VerifyJson(dir)["verified"].get<bool>());
  // The lesson's subject_data ({"nodes", "rate"}) is read by type too.
  const std::string lesson = FreshDir("ev_malformed_lesson");
  ASSERT_EQ(RunLpv("certify lesson --no-search --quiet --evidence " + lesson).status, 0);
  const nlohmann::json lesson_doc = nlohmann::json::parse(ReadTextFile(lesson + "/evidence.json"));
  const std::vector<Case> lesson_cases = {
      {[](nlohmann::json& d) { d["subject_data"]["nodes"] = "x"; },
       "evidence.json: subject_data.nodes: expected a JSON list, not a string (got \"x\")"},
      {[](nlohmann::json& d) { d["subject_data"].erase("rate"); }, "evidence.json: subject_data.rate: missing required key"},
  };
  for (const Case& c : lesson_cases) {
    nlohmann::json doc = lesson_doc;
    c.edit(doc);
    std::ofstream(lesson + "/evidence.json") << doc.dump(2);
    const auto r = RunLpv("verify " + lesson);
    EXPECT_EQ(r.status, 2) << c.expected << "\n" << r.err << r.out;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  }
}

TEST(EvidenceTest, PolytopeRateComesFromTheModel) {
  // P certified for time-invariant weights (simplex_rate 0) of a pair with
  // no common quadratic Lyapunov function; the same P at |alpha'| <= 5 is
  // re-checked with the rate of the (forged) model, not of the document.
  const std::string pair = R"({"format": "lpv-problem/1", "name": "pair", "simplex_rate": RATE,
    "A": {"vertices": [[[-1, -1], [1, -1]], [[-1, -10], [0.1, -1]]]}})";
  auto with_rate = [&](const std::string& r) {
    std::string t = pair;
    t.replace(t.find("RATE"), 4, r);
    return t;
  };
  const std::string path = ScratchPath("ev_pair.json");
  std::ofstream(path) << with_rate("0");
  const std::string dir = FreshDir("ev_pair");
  ASSERT_EQ(RunLpv("certify " + path + " --lyapunov affine --evidence " + dir).status, 0);
  ASSERT_TRUE(VerifyJson(dir)["verified"].get<bool>());
  Forge(dir, "model.json", with_rate("5"));
  EXPECT_FALSE(VerifyJson(dir)["verified"].get<bool>());
}

}  // namespace
}  // namespace lpv
