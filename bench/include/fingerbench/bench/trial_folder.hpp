#pragma once
// One trial as a folder, as `fingerbench run` writes it and results/plots/figure6.py reads it:
// series.csv (the 30 Hz series with the decision events of each sample) and summary.json
// (sim::summary_json, plus "build": the git revision and version of this fingerbench). The report's
// Figure-6 plots of chosen trials use the same folders.
#include <filesystem>
#include <string>

#include "fingerbench/sim/trial.hpp"

namespace fingerbench::bench {

// Header "time_s,phase,F1,F2,F3,SPREAD,p1_kpa,...,events"; `events` holds the events in
// [t_i, t_{i+1}) as "action:reason:finger" separated by ';' (advance, accept and skip left out).
// cone1..cone3: how much of its friction cone each finger uses on the object (1 = sliding;
// sim::HandContactForces::cone_use). tipF_x_m..tipF_z_m: fingertip F's position in the world frame
// (empty cells when the series has none, as read back from a database).
std::string series_csv(const sim::TrialResult& result);

// Writes DIR/series.csv, DIR/summary.json and, when the trial recorded one, DIR/replay.bin
// (replay_file.hpp), each atomically, creating DIR.
void write_trial_folder(const std::filesystem::path& dir, const sim::TrialResult& result);

// results/plots/figure6.py under $FINGERBENCH_DATA_DIR if set, else under the source tree.
std::filesystem::path default_figure6_script();

}  // namespace fingerbench::bench
