// Turns a results database of this fingerbench into one of schema version 1, as the first
// stores wrote it: drops what versions 2 to 4 added (bench/src/results_store.cpp), for tests
// of the upgrade path.
#pragma once

#include <string>

#include "fingerbench/bench/sqlite.hpp"

namespace fingerbench::testing {

inline void downgrade_to_schema_1(bench::Database& db) {
  for (const char* c : {"stop_evaluated", "stop_justified", "stop_rule", "counterfactual_policy",
                        "counterfactual_outcome", "counterfactual_slip_mm",
                        "counterfactual_contact_breaks", "counterfactual_wall_s", "stop_note"}) {
    db.exec(std::string("ALTER TABLE trials DROP COLUMN ") + c);
  }
  db.exec("ALTER TABLE trial_params DROP COLUMN position");
  db.exec("ALTER TABLE experiments DROP COLUMN fake_trials");
  db.exec("DELETE FROM meta WHERE key = 'trials'");
  for (const char* c : {"tip1_x_m", "tip1_y_m", "tip1_z_m", "tip2_x_m", "tip2_y_m", "tip2_z_m",
                        "tip3_x_m", "tip3_y_m", "tip3_z_m"}) {
    db.exec(std::string("ALTER TABLE trial_series DROP COLUMN ") + c);
  }
  db.exec("UPDATE meta SET value = '1' WHERE key = 'schema_version'");
}

}  // namespace fingerbench::testing
