#pragma once
// The fingerbench subcommands. Each takes its own argv, whose argv[0] is the subcommand's name,
// parses it with ArgParser (args.hpp) and returns the process exit code. Throwing is fine: main()
// turns UsageError into exit 2, HelpRequested into the usage on stdout and exit 0, and any other
// exception into one line on stderr and exit 1.
//
// To add a subcommand: declare run_<name> here, define it in cmd_<name>.cpp, and add one row to
// the table in main.cpp.

namespace fingerbench::cli {

int run_replay(int argc, char** argv);
int run_plan(int argc, char** argv);
int run_run(int argc, char** argv);
int run_hw(int argc, char** argv);
int run_sweep(int argc, char** argv);   // cmd_sweep.cpp
int run_merge(int argc, char** argv);   // cmd_results.cpp
int run_export(int argc, char** argv);  // cmd_results.cpp
int run_report(int argc, char** argv);  // cmd_results.cpp
int run_loop_timing(int argc, char** argv);
int run_learn(int argc, char** argv);     // cmd_learn.cpp
int run_hand_emu(int argc, char** argv);  // cmd_hand_emu.cpp
int run_validate(int argc, char** argv);  // cmd_validate.cpp
int run_list(int argc, char** argv);      // cmd_list.cpp
int run_view(int argc, char** argv);      // cmd_view.cpp

}  // namespace fingerbench::cli
