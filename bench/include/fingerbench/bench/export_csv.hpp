#pragma once
// `fingerbench export DB --csv OUT`: tables of a results database for pandas and R (RFC 4180
// quoting; reals in the shortest form that reads back exactly; a missing value is an empty field,
// integer columns such as the 0/1 flags hold integers only).
//
//   trials (default): one row per trial. Every column of the trials table except params_json,
//     then the derived peak_pressure_kpa, readjustments_total and contact_breaks_total, then one
//     column "param.KEY" per override key found in trial_params (empty where a trial does not
//     set it), except keys that are trials columns already (object, policy). With all_params,
//     then one column "in_force.PATH" per parameter the simulator reported in force (params_json
//     flattened: object.mass_kg, thresholds.F1.readjust_kpa, ...; booleans as 1/0, lists as
//     JSON), for every trial.
//   events: one row per decision event (trial_events), series: one row per 30 Hz sample
//     (trial_series), each led by the trial's trial_index, trial_id, scenario, object, policy,
//     seed and outcome: long tables to group or join on trial_index.
#include <cstddef>
#include <filesystem>

namespace fingerbench::bench {

enum class ExportTable { Trials, Events, Series };

struct ExportOptions {
  ExportTable table = ExportTable::Trials;
  bool all_params = false;  // trials only
};

// `out` "-" writes to standard output. A regular file (or a new one) is written through a
// temporary renamed into place; a FIFO, device, socket or symbolic link is written in place,
// never replaced. Throws on a folder. Returns the number of rows.
std::size_t export_csv(const std::filesystem::path& db, const std::filesystem::path& out,
                       const ExportOptions& options = {});

}  // namespace fingerbench::bench
