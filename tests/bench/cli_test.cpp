// The CLI as a new user meets it: `list`, `run --help`, a mistyped --set key, --version and the
// build revision in summary.json, an unknown scenario, and the bash completion.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_process.hpp"
#include "fingerbench/bench/provenance.hpp"
#include "fingerbench/core/policy_registry.hpp"
#include "fingerbench/objects/catalogue.hpp"
#include "fingerbench/sim/scenario.hpp"
#include "fingerbench/sim/scenario_keys.hpp"
#include "test_dir.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kBinary = fingerbench::testing::fingerbench_binary();
const fs::path kCompletion =
    fs::path(FINGERBENCH_SOURCE_DIR) / "bench" / "cli" / "fingerbench-completion.bash";

using Output = fingerbench::testing::CliResult;
using fingerbench::testing::slurp;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = fingerbench::testing::fresh_test_dir("test-cli-tmp"); }
  void TearDown() override { fs::remove_all(dir_); }

  // A shell command line (already quoted), run with stdout and stderr captured.
  Output shell(const std::string& command) const {
    return fingerbench::testing::run_shell("cd '" + dir_.string() + "' && " + command, dir_ / "io");
  }
  Output fingerbench(const std::string& args) const {
    return shell("'" + kBinary.string() + "' " + args);
  }
  // What the completion offers when the words typed so far are `words` (the last one, maybe
  // empty, is the word being completed), one per line.
  std::string complete(const std::string& words) const {
    const std::string script = "source '" + kCompletion.string() + "'; COMP_WORDS=('" +
                               kBinary.string() + "' " + words +
                               "); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); _fingerbench; "
                               "printf '%s\\n' \"${COMPREPLY[@]}\"";
    const std::string file = (dir_ / "complete.sh").string();
    std::ofstream(file) << script << '\n';
    const Output o = shell("bash '" + file + "'");
    EXPECT_EQ(o.exit_code, 0) << o.err;
    return o.out;
  }

  fs::path dir_;
};

bool has_line(const std::string& text, const std::string& line) {
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l == line) return true;
  return false;
}

// A line "NAME   DESCRIPTION": the name, padding, the description.
bool has_row(const std::string& text, const std::string& name, const std::string& description) {
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (!l.starts_with(name + " ") || !l.ends_with(" " + description)) continue;
    const std::string middle = l.substr(name.size(), l.size() - name.size() - description.size());
    if (middle.find_first_not_of(' ') == std::string::npos) return true;
  }
  return false;
}

TEST_F(Cli, ListPoliciesGivesEveryRegisteredPolicyWithItsDescription) {
  const Output o = fingerbench("list policies");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  for (const auto& p : fingerbench::core::policy_catalogue())
    EXPECT_TRUE(has_row(o.out, std::string(p.name), std::string(p.summary)))
        << p.name << " missing from:\n"
        << o.out;
}

TEST_F(Cli, ListObjectsAndScenariosGiveEachNameADescriptionLine) {
  const Output objects = fingerbench("list objects");
  ASSERT_EQ(objects.exit_code, 0) << objects.err;
  for (const std::string& name : fingerbench::objects::object_names())
    EXPECT_TRUE(std::regex_search(objects.out, std::regex("(^|\n)" + name + " +[A-Z][^\n]+\n")))
        << name << " missing or without a description in:\n"
        << objects.out;
  const Output scenarios = fingerbench("list scenarios");
  ASSERT_EQ(scenarios.exit_code, 0) << scenarios.err;
  for (const std::string& name : fingerbench::sim::scenario_names())
    EXPECT_TRUE(std::regex_search(scenarios.out, std::regex("(^|\n)" + name + " +[A-Z][^\n]+\n")))
        << name << " missing or without a description in:\n"
        << scenarios.out;
}

TEST_F(Cli, ListKeysNamesEveryDocumentedKeyAndNamesOnlyListsJustThem) {
  const Output o = fingerbench("list keys");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const Output names = fingerbench("list keys --names");
  ASSERT_EQ(names.exit_code, 0) << names.err;
  std::size_t n = 0;
  for (const auto& k : fingerbench::sim::scenario_keys()) {
    EXPECT_NE(o.out.find(std::string(k.key) + "  "), std::string::npos) << k.key;
    EXPECT_TRUE(has_line(names.out, std::string(k.key))) << k.key;
    ++n;
  }
  EXPECT_EQ(static_cast<std::size_t>(std::count(names.out.begin(), names.out.end(), '\n')), n);
}

TEST_F(Cli, ListOfSomethingUnknownIsAUsageError) {
  const Output o = fingerbench("list colours");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("unknown list 'colours' (policies, objects, scenarios or keys)"),
            std::string::npos)
      << o.err;
}

TEST_F(Cli, RunHelpListsEveryPolicyAndSaysOneOfScenarioAndObjectIsRequired) {
  const Output o = fingerbench("run --help");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  for (const auto& p : fingerbench::core::policy_catalogue())
    EXPECT_TRUE(std::regex_search(o.out, std::regex("\n  " + std::string(p.name) + " +\\S")))
        << p.name << " not listed in:\n"
        << o.out;
  EXPECT_NE(o.out.find("Exactly one of --scenario and --object\nis required"), std::string::npos)
      << o.out;
  EXPECT_NE(o.out.find("$FINGERBENCH_DATA_DIR"), std::string::npos) << o.out;
  for (const char* args : {"run --out x", "run --scenario default --object tin --out x"}) {
    const Output bad = fingerbench(args);
    EXPECT_EQ(bad.exit_code, 2) << args;
    EXPECT_NE(bad.err.find("exactly one of --scenario and --object is required"), std::string::npos)
        << bad.err;
  }
}

TEST_F(Cli, TopLevelHelpDocumentsTheDataFolder) {
  const Output o = fingerbench("--help");
  ASSERT_EQ(o.exit_code, 0);
  EXPECT_NE(o.out.find("$FINGERBENCH_DATA_DIR"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("list "), std::string::npos) << o.out;
}

TEST_F(Cli, AMistypedKeyInASweepFileIsNamedOnceAtItsLine) {
  std::ofstream(dir_ / "bad.yaml") << "name: bad\nscenario: default\naxes:\n  - grid:\n"
                                      "      object.frction: [0.3]\n";
  const Output o = fingerbench("sweep bad.yaml --dry-run");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("bad.yaml:5:"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("key 'object.frction': unknown key"), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find("--set"), std::string::npos) << o.err;
  const auto first = o.err.find("'object.frction'");
  EXPECT_EQ(o.err.find("'object.frction'", first + 1), std::string::npos) << o.err;
}

TEST_F(Cli, AMistypedObjectKeyIsNamedWholeAsTyped) {
  const Output o = fingerbench("run --scenario paper-cylinder --set object.frction=0.3 --out t");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("--set object.frction=0.3: key 'object.frction': unknown key"),
            std::string::npos)
      << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "t"));
  const Output range = fingerbench("run --scenario paper-cylinder --set object.mass=-1 --out t");
  EXPECT_NE(range.err.find("--set object.mass=-1: key 'object.mass': value -1 is out of range"),
            std::string::npos)
      << range.err;
}

TEST_F(Cli, UnknownScenarioSaysWhereItLooked) {
  const Output o = fingerbench("run --scenario nope --out t");
  EXPECT_EQ(o.exit_code, 1);
  const std::string looked = (fingerbench::sim::scenario_directory() / "nope.yaml").string();
  EXPECT_NE(o.err.find("no " + looked), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("FINGERBENCH_DATA_DIR"), std::string::npos) << o.err;
  // With the variable set, the message names that folder instead.
  const Output env = shell("FINGERBENCH_DATA_DIR='" + dir_.string() + "' '" + kBinary.string() +
                           "' run --scenario nope --out t");
  EXPECT_NE(env.err.find("no " + (dir_ / "scenarios" / "nope.yaml").string()), std::string::npos)
      << env.err;
}

TEST_F(Cli, VersionAndSummaryCarryTheRevisionTheBinaryWasBuiltFrom) {
  const std::string revision = fingerbench::bench::build_git_revision();
  EXPECT_TRUE(std::regex_match(revision, std::regex("[0-9a-f]{40}(\\+dirty)?|unknown")))
      << revision;
  const Output v = fingerbench("--version");
  ASSERT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find("(git " + revision + ")"), std::string::npos) << v.out;
  const Output run = fingerbench(
      "run --scenario paper-cylinder --set 'path.translate_m=[0, 0, 0.002]' --no-figure --out t");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir_ / "t" / "summary.json"));
  EXPECT_EQ(summary.at("build").at("git_revision"), revision);
  // The same revision in any working directory: it is not read from a checkout at run time.
  const Output elsewhere = shell("cd / && '" + kBinary.string() + "' --version");
  EXPECT_EQ(elsewhere.out, v.out);
}

TEST_F(Cli, CompletionOffersSubcommandsOptionsAndNames) {
  EXPECT_TRUE(has_line(complete("sw"), "sweep"));
  EXPECT_TRUE(has_line(complete("li"), "list"));
  EXPECT_TRUE(has_line(complete("run --pol"), "--policy"));
  EXPECT_TRUE(has_line(complete("sweep --res"), "--resume"));
  const std::string policies = complete("run --policy ''");
  for (const auto& p : fingerbench::core::policy_catalogue())
    EXPECT_TRUE(has_line(policies, std::string(p.name))) << p.name << " not in:\n" << policies;
  EXPECT_TRUE(has_line(complete("run --scenario paper-c"), "paper-cylinder"));
  EXPECT_TRUE(has_line(complete("run --object soda"), "soda-can"));
  EXPECT_TRUE(has_line(complete("run --set thresholds.F3.saf"), "thresholds.F3.safety_kpa="));
  EXPECT_TRUE(has_line(complete("list k"), "keys"));
  EXPECT_EQ(complete("run --object zzz"), "\n");  // nothing matches: nothing offered
}

}  // namespace
