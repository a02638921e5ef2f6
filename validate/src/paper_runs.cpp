#include "paper_runs.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "fingerbench/bench/subprocess.hpp"
#include "fingerbench/bench/trial_folder.hpp"
#include "fingerbench/sim/hand_config.hpp"
#include "fingerbench/sim/planner.hpp"
#include "fingerbench/sim/scenario.hpp"
#include "trials.hpp"

namespace fingerbench::validate {
namespace {

std::vector<std::string> split(std::string_view text, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(sep, start);
    parts.emplace_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) return parts;
    start = end + 1;
  }
}

double cell_number(const std::string& cell) { return cell.empty() ? kNaN : std::stod(cell); }

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A name's FNV-1a hash: std::hash differs between standard libraries, the seeds must not.
std::uint64_t stable_hash(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

// Uniform in [lo, hi] from mt19937_64's bits (std::uniform_real_distribution's algorithm is
// implementation-defined).
double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

}  // namespace

TrialRecord read_trial(const nlohmann::json& summary, std::string_view series_csv) {
  TrialRecord t;
  t.outcome = summary.at("outcome").get<std::string>();
  t.stop_finger = summary.at("stop_finger").is_null() ? 0 : summary.at("stop_finger").get<int>();
  t.readjustments = summary.at("metrics").at("readjustments").get<std::array<int, 3>>();
  const nlohmann::json& timeline = summary.at("params").at("timeline");
  t.task_start_s = timeline.at("task_start_s").get<double>();
  t.task_end_s = timeline.at("task_end_s").get<double>();

  std::vector<std::string> lines = split(series_csv, '\n');
  if (lines.empty()) throw std::runtime_error("series.csv: empty");
  const std::vector<std::string> header = split(lines[0], ',');
  const auto column = [&header](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw std::runtime_error("series.csv: no column " + name);
  };
  const std::size_t c_time = column("time_s"), c_phase = column("phase"),
                    c_events = column("events");
  const std::array<std::size_t, 3> c_p{column("p1_kpa"), column("p2_kpa"), column("p3_kpa")};
  const std::array<std::size_t, 3> c_inner{column("inner_x_m"), column("inner_y_m"),
                                           column("inner_z_m")};
  for (std::size_t l = 1; l < lines.size(); ++l) {
    if (lines[l].empty()) continue;
    const std::vector<std::string> cells = split(lines[l], ',');
    if (cells.size() != header.size())
      throw std::runtime_error("series.csv line " + std::to_string(l + 1) + ": " +
                               std::to_string(cells.size()) + " cells, header has " +
                               std::to_string(header.size()));
    TrialFrame f;
    f.time_s = std::stod(cells[c_time]);
    f.phase = cells[c_phase];
    for (std::size_t i = 0; i < 3; ++i) {
      f.pressure_kpa[i] = cell_number(cells[c_p[i]]);
      f.inner_mass_m[i] = cell_number(cells[c_inner[i]]);
    }
    // Events as "action:reason:finger", ';'-separated.
    if (!cells[c_events].empty())
      for (const std::string& e : split(cells[c_events], ';')) {
        const std::vector<std::string> parts = split(e, ':');
        if (parts.size() != 3) continue;
        const int finger = std::stoi(parts[2]);
        if (parts[0] == "readjust" && finger >= 1 && finger <= 3)
          ++f.readjustments[static_cast<std::size_t>(finger - 1)];
        if (parts[0] == "stop") {
          f.stop = true;
          f.stop_finger = finger;
        }
      }
    t.frames.push_back(std::move(f));
  }
  return t;
}

TrialRecord run_trial_here(sim::TrialRequest request) {
  request.record_series = true;
  const sim::TrialResult result = sim::run_trial(request);
  return read_trial(sim::summary_json(result), bench::series_csv(result));
}

TrialRecord run_trial_with_sse2_libm(const std::filesystem::path& exe,
                                     const sim::TrialRequest& request,
                                     const std::filesystem::path& dir) {
  if (exe.empty())
    throw std::runtime_error("no fingerbench executable (CheckContext::self_exe) for the SSE2 run");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<std::string> args{exe.string(),  "run",
                                "--scenario",  request.scenario,
                                "--seed",      std::to_string(request.seed),
                                "--out",       (dir / "trial").string(),
                                "--no-figure", "--no-replay"};
  for (const auto& [key, value] : request.overrides) {
    args.emplace_back("--set");
    args.push_back(key + "=" + value);
  }
  const std::filesystem::path log = dir / "log.txt";
  bench::ProgramOptions options;
  options.output = log;
  options.environment = {std::string("GLIBC_TUNABLES=") + kSse2LibmTunables};
  const int status = bench::run_program(args, options);
  if (status != 0)
    throw std::runtime_error("SSE2-libm child run of " + request.scenario + " failed (status " +
                             std::to_string(status) + "): " + bench::last_line(log));
  TrialRecord trial = read_trial(nlohmann::json::parse(read_text(dir / "trial" / "summary.json")),
                                 read_text(dir / "trial" / "series.csv"));
  std::filesystem::remove_all(dir);  // read; a failed run's folder stays for its log
  return trial;
}

nlohmann::json Perturbation::to_json() const {
  return {{"index", index},
          {"object_in_palm_m", object_in_palm_m},
          {"offset_mm", offset_mm},
          {"friction", friction},
          {"friction_factor", friction_factor}};
}

Perturbation perturb_scenario(const std::string& scenario, int index) {
  // The unperturbed experiment as its scenario defines it (no `extra`: that is the configuration
  // under test, applied on top of these overrides).
  const sim::Scenario s = sim::load_scenario(scenario);
  sim::HandConfig hand;  // run_trial plans with the default hand geometry too
  Eigen::Vector3d pose =
      sim::default_setup(s.object, hand.geometry, s.hand.spread_rad).object_pose.translation();
  if (s.grasp.object_in_palm_m) pose = *s.grasp.object_in_palm_m;

  std::seed_seq seq{static_cast<std::uint32_t>(stable_hash(scenario)),
                    static_cast<std::uint32_t>(stable_hash(scenario) >> 32),
                    static_cast<std::uint32_t>(index)};
  std::mt19937_64 rng(seq);
  Perturbation p;
  p.index = index;
  for (int i = 0; i < 3; ++i) {
    p.offset_mm[static_cast<std::size_t>(i)] = uniform(rng, -1.0, 1.0);
    p.object_in_palm_m[static_cast<std::size_t>(i)] =
        pose[i] + 1e-3 * p.offset_mm[static_cast<std::size_t>(i)];
  }
  p.friction_factor = uniform(rng, 0.95, 1.05);
  p.friction = s.object.friction * p.friction_factor;
  p.overrides = {{"grasp.object_in_palm_m", "[" + fmt(p.object_in_palm_m[0], 7) + ", " +
                                                fmt(p.object_in_palm_m[1], 7) + ", " +
                                                fmt(p.object_in_palm_m[2], 7) + "]"},
                 {"object.friction", fmt(p.friction, 5)}};
  return p;
}

}  // namespace fingerbench::validate
