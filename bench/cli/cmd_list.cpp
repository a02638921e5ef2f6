// fingerbench list policies|objects|scenarios|keys: what a scenario, a sweep or --set can name,
// one line of description each (also what the bash completion offers).
#include <algorithm>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "data_dir.hpp"
#include "fingerbench/core/policy_registry.hpp"
#include "fingerbench/objects/catalogue.hpp"
#include "fingerbench/sim/scenario.hpp"
#include "fingerbench/sim/scenario_keys.hpp"

namespace fingerbench::cli {
namespace {

struct Row {
  std::string name;
  std::string description;
};

// Descriptions are free text (folded YAML); the list keeps one line per entry.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

void print(const std::vector<Row>& rows, bool names_only) {
  std::size_t width = 0;
  for (const Row& r : rows) width = std::max(width, r.name.size());
  for (const Row& r : rows) {
    if (names_only) {
      std::cout << r.name << '\n';
      continue;
    }
    std::cout << r.name << std::string(width + 2 - r.name.size(), ' ') << r.description << '\n';
  }
}

std::vector<Row> policies() {
  std::vector<Row> rows;
  for (const core::PolicyInfo& p : core::policy_catalogue())
    rows.push_back({std::string(p.name), std::string(p.summary)});
  return rows;
}

std::vector<Row> objects_in_catalogue() {
  std::vector<Row> rows;
  for (const std::string& name : objects::object_names())
    rows.push_back({name, one_line(objects::load_object(name).description)});
  return rows;
}

std::vector<Row> scenarios() {
  std::vector<Row> rows;
  for (const std::string& name : sim::scenario_names())
    rows.push_back({name, one_line(sim::load_scenario(name).description)});
  return rows;
}

std::vector<Row> keys() {
  std::vector<Row> rows;
  for (const sim::ScenarioKey& k : sim::scenario_keys())
    rows.push_back(
        {std::string(k.key), std::string(k.meaning) + " [e.g. " + std::string(k.example) + "]"});
  return rows;
}

}  // namespace

int run_list(int argc, char** argv) {
  ArgParser p("fingerbench list",
              "List what a scenario, a sweep file or --set can name, with a line of description.");
  p.positional("WHAT", "policies, objects, scenarios or keys");
  p.flag("--names", "names only, one per line (for scripts and shell completion)");
  p.epilog(
      "keys are the --set keys of `run` and `sweep` (scenarios/README.md has the details;\n"
      "object.KEY changes a field of the object file, objects/README.md).\n\n" +
      data_dir_help());
  const Args args = p.parse(argc, argv);
  const std::string& what = args.get("WHAT");
  const bool names_only = args.flag("--names");
  if (what == "policies")
    print(policies(), names_only);
  else if (what == "objects")
    print(objects_in_catalogue(), names_only);
  else if (what == "scenarios")
    print(scenarios(), names_only);
  else if (what == "keys")
    print(keys(), names_only);
  else
    throw UsageError("fingerbench list: unknown list '" + what +
                     "' (policies, objects, scenarios or keys)");
  return 0;
}

}  // namespace fingerbench::cli
