#pragma once
// Where fingerbench finds its data (scenarios/, objects/, thresholds/, sweeps/, the plot scripts):
//   1. $FINGERBENCH_DATA_DIR when set;
//   2. else PREFIX/share/fingerbench when the binary runs from PREFIX/bin (after cmake --install);
//   3. else the source tree it was built from.
// The modules read FINGERBENCH_DATA_DIR themselves (sim/scenario.hpp, objects/catalogue.hpp, ...),
// so case 2 sets it for them at start-up, before any thread exists.
#include <filesystem>
#include <string>

namespace fingerbench::cli {

// Sets FINGERBENCH_DATA_DIR to the installed data next to this executable when it is unset
// and that folder exists.
void use_installed_data_if_present();

// The data folder in force and why, one line, e.g. "/usr/share/fingerbench (installed)".
std::string data_dir_in_force();

// The help paragraph on FINGERBENCH_DATA_DIR.
std::string data_dir_help();

}  // namespace fingerbench::cli
