// fingerbench learn: the paper's threshold learning (section 4) for one object in simulation.
// Writes a thresholds file (io/thresholds_file.hpp) that `run`/`sweep` (thresholds.* keys) and
// `hw run --thresholds` accept, and prints every set of trials and how many trials it took.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "fingerbench/io/files.hpp"
#include "fingerbench/io/thresholds_file.hpp"
#include "fingerbench/sim/threshold_learning.hpp"

namespace fingerbench::cli {
namespace {

std::pair<std::string, std::string> split_set(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError("--set " + text + ": expected KEY=VALUE");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    unsigned long long v = 0;
    try {
      v = std::stoull(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || item.front() == '-')
      throw UsageError("--seeds " + text + ": expected comma-separated integers >= 0");
    seeds.push_back(v);
  }
  if (seeds.empty()) throw UsageError("--seeds must name at least one seed");
  return seeds;
}

std::string finger_columns(const core::Thresholds& t) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2);
  for (std::size_t f = 0; f < core::kFingerCount; ++f)
    out << "  F" << f + 1 << ' ' << t.finger[f].safety_kpa << '/' << t.finger[f].readjust_kpa;
  return out.str();
}

void print_result(const sim::LearningResult& r, std::ostream& out) {
  out << std::fixed << std::setprecision(2);
  out << "object " << r.object << ": holds down to a grasp torque of " << std::setprecision(4)
      << r.holding_torque_nm << " N*m, pressure at the end of the lift" << std::setprecision(2);
  for (std::size_t f = 0; f < core::kFingerCount; ++f)
    out << " F" << f + 1 << ' ' << r.holding_pressure_kpa[f];
  out << " kPa\nsets (safety/readjust kPa):\n";
  for (const sim::SetRecord& s : r.sets) {
    out << "  " << s.stage << finger_columns(s.thresholds) << "  trials " << s.trials
        << " completed " << s.completed << " stops " << s.stops << " timeouts " << s.timeouts
        << " max slip " << s.max_slip_mm << " mm"
        << (s.failures ? "  FAIL " + s.first_failure : "  pass") << '\n';
  }
  out << "initial:" << finger_columns(r.initial) << "\nlearned:" << finger_columns(r.learned)
      << (r.safety_converged ? "" : "  (safety did NOT converge: no raised set passed)") << '\n'
      << "trials: " << r.total_trials() << " (" << r.probe_trials << " grasp-torque probes + "
      << r.set_trials << " manipulation trials in " << r.sets.size() << " sets)\n";
}

std::string provenance_header(const sim::LearningOptions& o, const sim::LearningResult& r) {
  std::ostringstream out;
  out << "# Learned by `fingerbench learn` (paper section 4) for object '" << r.object
      << "', scenario '" << o.scenario << "', policy '" << o.policy << "'.\n# Seeds:";
  for (const auto s : o.seeds) out << ' ' << s;
  out << "; slip tolerance " << o.slip_tolerance_mm << " mm; " << r.total_trials() << " trials ("
      << r.probe_trials << " probes + " << r.set_trials << " in " << r.sets.size()
      << " sets); safety " << (r.safety_converged ? "converged" : "did NOT converge") << ".\n";
  return out.str();
}

}  // namespace

int run_learn(int argc, char** argv) {
  ArgParser p("fingerbench learn",
              "Learn an object's safety and readjustment thresholds in simulation (paper, section "
              "4).");
  p.option("--object", "NAME", "catalogue object", Required::Yes);
  p.option("--scenario", "NAME", "base scenario (name or path)", "default");
  p.option("--policy", "NAME", "policy the thresholds are learned for (fingerbench list policies)",
           "paper");
  p.option("--trials-per-set", "N", "trials per set (0 = manipulations x seeds)", "0");
  p.option("--seeds", "LIST", "comma-separated seeds of the set's trials", "0,1");
  p.option("--slip-tolerance-mm", "MM", "slip above this fails a trial", "2");
  p.option("--margin", "FRACTION", "initial readjust = safety * (1 + FRACTION)", "0.5");
  p.option("--raise-factor", "F", "safety *= F after a failed set", "1.25");
  p.option("--max-raise-rounds", "N", "raised sets at most", "6");
  p.option("--lower-fraction", "FRACTION", "readjust lowered by this fraction of the band", "0.25");
  p.repeated("--set", "KEY=VALUE",
             "override a scenario value for every trial (fingerbench list keys)");
  p.option("--out", "FILE", "thresholds file to write (default thresholds/NAME.yaml)");
  p.flag("--stops-fail", "a stopped trial fails its set (the paper counts only slip and breaks)");
  p.flag("--quiet", "do not print one line per trial on stderr");
  p.epilog(
      "The set: short translations (+-5 mm along the palm's y) and rotations (+-3 deg) with each "
      "seed.\nUse the result with `fingerbench hw run --thresholds FILE`, or in run/sweep with the "
      "thresholds.* keys.\n");
  const Args args = p.parse(argc, argv);

  sim::LearningOptions o;
  o.object = args.get("--object");
  o.scenario = args.get("--scenario");
  o.policy = args.get("--policy");
  const std::int64_t per_set = args.integer("--trials-per-set");
  if (per_set < 0) throw UsageError("--trials-per-set must be >= 0");
  o.trials_per_set = static_cast<int>(per_set);
  o.seeds = parse_seeds(args.get("--seeds"));
  o.slip_tolerance_mm = args.number("--slip-tolerance-mm");
  o.readjust_margin = args.number("--margin");
  o.safety_raise_factor = args.number("--raise-factor");
  o.max_raise_rounds = static_cast<int>(args.integer("--max-raise-rounds"));
  o.readjust_lower_fraction = args.number("--lower-fraction");
  o.stop_fails = args.flag("--stops-fail");
  for (const std::string& s : args.all("--set")) o.overrides.push_back(split_set(s));
  int trial_no = 0;
  if (!args.flag("--quiet")) {
    o.on_trial = [&trial_no](const std::string& stage, const sim::TrialResult& t) {
      std::cerr << "learn: trial " << ++trial_no << " (" << stage << ", seed " << t.seed
                << "): " << sim::to_string(t.outcome) << ", slip " << std::fixed
                << std::setprecision(2) << t.metrics.slip_mm << " mm\n";
    };
  }

  const sim::LearningResult result = sim::learn_thresholds(o);
  print_result(result, std::cout);
  const std::filesystem::path out =
      args.find("--out") ? std::filesystem::path(args.get("--out"))
                         : std::filesystem::path("thresholds") / (result.object + ".yaml");
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  io::write_text_file_atomically(
      out, provenance_header(o, result) + io::format_thresholds(result.learned));
  std::cout << "wrote " << out.string() << '\n';
  if (!result.safety_converged)
    std::cerr << "fingerbench learn: warning: no raised set passed; the file holds the highest "
                 "thresholds tried\n";
  return 0;
}

}  // namespace fingerbench::cli
