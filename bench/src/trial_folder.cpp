#include "fingerbench/bench/trial_folder.hpp"

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

#include "fingerbench/bench/provenance.hpp"
#include "fingerbench/bench/replay_file.hpp"
#include "fingerbench/io/files.hpp"

namespace fingerbench::bench {

std::string series_csv(const sim::TrialResult& r) {
  std::ostringstream out;
  out << std::setprecision(10);
  out << "time_s,phase,F1,F2,F3,SPREAD,p1_kpa,p2_kpa,p3_kpa,x_m,y_m,z_m,qw,qx,qy,qz,"
         "target1,target2,target3,prox1_n,prox2_n,prox3_n,dist1_n,dist2_n,dist3_n,tau1_nm,tau2_nm,"
         "tau3_nm,cone1,cone2,cone3,inner_x_m,inner_y_m,inner_z_m,tip1_x_m,tip1_y_m,tip1_z_m,tip2_"
         "x_m,"
         "tip2_y_m,tip2_z_m,tip3_x_m,tip3_y_m,tip3_z_m,events\n";
  std::size_t e = 0;
  for (std::size_t i = 0; i < r.series.size(); ++i) {
    const sim::SeriesSample& s = r.series[i];
    const double until = i + 1 < r.series.size() ? r.series[i + 1].time_s : 1e300;
    out << s.time_s << ',' << s.phase;
    for (auto c : s.counts) out << ',' << c;
    for (double p : s.max_pressure_kpa) out << ',' << p;
    for (double v : s.object_pose) out << ',' << v;
    for (std::size_t f = 0; f < 3; ++f) out << ',' << s.target_counts[f];
    for (double v : s.proximal_force_n) out << ',' << v;
    for (double v : s.distal_force_n) out << ',' << v;
    for (double v : s.torque_limit_nm) out << ',' << v;
    for (double v : s.cone_use) out << ',' << v;
    // The inner mass in the object frame; empty cells for objects without one.
    for (double v : s.inner_mass_in_object_m) {
      out << ',';
      if (std::isfinite(v)) out << v;
    }
    // Each fingertip's position; empty cells where not recorded.
    for (const auto& tip : s.fingertip_m) {
      for (double v : tip) {
        out << ',';
        if (std::isfinite(v)) out << v;
      }
    }
    out << ',';
    bool first = true;
    while (e < r.events.size() && r.events[e].time_s < until) {
      const core::Event& ev = r.events[e++];
      if (ev.action == core::Action::Advance || ev.action == core::Action::Accept ||
          ev.action == core::Action::Skip)
        continue;
      out << (first ? "" : ";") << core::to_string(ev.action) << ':' << core::to_string(ev.reason)
          << ':' << ev.finger;
      first = false;
    }
    out << '\n';
  }
  return out.str();
}

void write_trial_folder(const std::filesystem::path& dir, const sim::TrialResult& result) {
  std::filesystem::create_directories(dir);
  io::write_text_file_atomically(dir / "series.csv", series_csv(result));
  nlohmann::json summary = sim::summary_json(result);
  // Which build produced the trial: the revision fingerbench was compiled from.
  summary["build"] = {{"git_revision", build_git_revision()},
                      {"fingerbench_version", FINGERBENCH_VERSION}};
  io::write_text_file_atomically(dir / "summary.json", summary.dump(2) + "\n");
  // A folder re-used without a replay must not keep an older trial's.
  if (result.replay.empty())
    std::filesystem::remove(dir / "replay.bin");
  else
    io::write_text_file_atomically(dir / "replay.bin", encode_replay(result));
}

std::filesystem::path default_figure6_script() {
  if (const char* env = std::getenv("FINGERBENCH_DATA_DIR"); env != nullptr && *env != '\0')
    return std::filesystem::path(env) / "results/plots/figure6.py";
  return std::filesystem::path(FINGERBENCH_SOURCE_DIR) / "results/plots/figure6.py";
}

}  // namespace fingerbench::bench
