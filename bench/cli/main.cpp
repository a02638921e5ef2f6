// fingerbench: one executable, one subcommand per task. See commands.hpp to add one.
#include <cstring>
#include <exception>
#include <iostream>
#include <span>
#include <string>
#include <string_view>

#include "args.hpp"
#include "commands.hpp"
#include "data_dir.hpp"
#include "fingerbench/bench/provenance.hpp"

namespace {

using namespace fingerbench::cli;

struct Subcommand {
  std::string_view name;
  std::string_view summary;
  int (*run)(int argc, char** argv);
};

// One row per subcommand, in the order --help lists them.
constexpr Subcommand kSubcommands[] = {
    {"replay", "feed a recorded tactile log through a policy and print its decisions", run_replay},
    {"run", "run one trial of a scenario in simulation (series, summary, figure)", run_run},
    {"plan", "plan an in-hand object motion and write the finger trajectory CSV", run_plan},
    {"hw", "the BH8-280 over SocketCAN: hw run, hw replay LOG, hw loop-timing", run_hw},
    {"sweep", "run a sweep file's trials on N threads into a results database", run_sweep},
    {"merge", "combine the shard databases of one sweep", run_merge},
    {"export", "export a results database as CSV (pandas, R)", run_export},
    {"report", "write report.md/.html with rates, intervals and plots of a database", run_report},
    {"learn", "learn an object's safety and readjustment thresholds in simulation", run_learn},
    {"loop-timing", "time the 30 Hz loop in real time (sim or hw): jitter, latency, misses",
     run_loop_timing},
    {"hand-emu", "emulate the BH8-280's pucks on SocketCAN, driven by the simulated hand",
     run_hand_emu},
    {"validate", "measure the simulator against physics and the paper (the fidelity suite)",
     run_validate},
    {"list", "list the policies, objects, scenarios or --set keys, a line of description each",
     run_list},
    {"view", "write a trial's 3-D replay page (hand, object, tactile pads) for a browser",
     run_view},
};

void print_help(std::ostream& out) {
  out << "usage: fingerbench <subcommand> [arguments]   (fingerbench <subcommand> --help)\n\n"
         "A benchmarking framework for tactile grasp-maintenance algorithms on the\n"
         "Barrett BH8-280 hand.\n\nsubcommands:\n";
  std::size_t width = 0;
  for (const Subcommand& s : kSubcommands) width = std::max(width, s.name.size());
  for (const Subcommand& s : kSubcommands)
    out << "  " << s.name << std::string(width + 2 - s.name.size(), ' ') << s.summary << '\n';
  out << "\noptions:\n  -h, --help  show this help\n"
         "  --version   print the version and the git revision it was built from\n\n"
      << data_dir_help();
}

int dispatch(int argc, char** argv) {
  if (argc < 2) {
    print_help(std::cerr);
    return 2;
  }
  const std::string_view first(argv[1]);
  if (first == "--help" || first == "-h" || first == "help") {
    print_help(std::cout);
    return 0;
  }
  if (first == "--version") {
    std::cout << "fingerbench " << FINGERBENCH_VERSION << " (git "
              << fingerbench::bench::build_git_revision() << ")\n";
    return 0;
  }
  for (const Subcommand& s : kSubcommands) {
    if (s.name != first) continue;
    try {
      return s.run(argc - 1, argv + 1);
    } catch (const HelpRequested& h) {
      std::cout << h.usage;
      return 0;
    } catch (const UsageError& e) {
      std::cerr << e.what() << '\n';
      return 2;
    }
  }
  std::cerr << "fingerbench: unknown subcommand '" << first << "' (see fingerbench --help)\n";
  return 2;
}

// Keeps a message to one line on stderr, as the CLI promises.
std::string one_line(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c == '\n' || c == '\r') c = ' ';
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    use_installed_data_if_present();
    return dispatch(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "fingerbench: error: " << one_line(e.what()) << '\n';
    return 1;
  } catch (...) {
    std::cerr << "fingerbench: error: unknown exception\n";
    return 1;
  }
}
