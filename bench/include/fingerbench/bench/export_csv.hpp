#pragma once
// `fingerbench export DB --csv OUT`: one flat row per trial for pandas and R. Columns: every
// column of the trials table except params_json, then the derived peak_pressure_kpa,
// readjustments_total and contact_breaks_total, then one column "param.KEY" per override key
// found in trial_params (empty where a trial does not set it). RFC 4180 quoting; reals in the
// shortest form that reads back exactly.
#include <cstddef>
#include <filesystem>

namespace fingerbench::bench {

// Written through a temporary file renamed into place. Returns the number of rows.
std::size_t export_csv(const std::filesystem::path& db, const std::filesystem::path& out);

}  // namespace fingerbench::bench
