#include "fingerbench/bench/report_figures.hpp"

#include <algorithm>
#include <atomic>
#include <limits>
#include <map>
#include <stdexcept>
#include <thread>
#include <tuple>

#include <nlohmann/json.hpp>

#include "fingerbench/bench/replay_page.hpp"
#include "fingerbench/bench/results_store.hpp"
#include "fingerbench/bench/subprocess.hpp"
#include "fingerbench/bench/sweep_plan.hpp"
#include "fingerbench/bench/trial_folder.hpp"

namespace fingerbench::bench {
namespace {

std::size_t depth(const std::string& key) {
  return static_cast<std::size_t>(std::count(key.begin(), key.end(), '.'));
}

// The enum value whose to_string is `text`. The enums count from 0 and their to_string says "?"
// past the last value, so values added later are found too.
template <class Enum>
Enum parse_enum(const std::string& text, const char* what) {
  for (int i = 0; i < 256; ++i) {
    const auto e = static_cast<Enum>(i);
    const std::string name = to_string(e);
    if (name == "?") break;
    if (text == name) return e;
  }
  throw std::runtime_error(std::string("unknown ") + what + " '" + text + "' in the database");
}

std::string trial_label(std::int64_t index) { return "trial " + std::to_string(index); }

// "object.friction=0.3, object.mass=0.15": the swept overrides of a trial.
std::string swept_params(const Database& db, std::int64_t index) {
  Statement q(db,
              "SELECT key, value FROM trial_params WHERE trial_index = ? AND swept = 1 ORDER BY "
              "coalesce(position, 0), key");
  q.bind(1, index);
  std::string text;
  while (q.step()) text += (text.empty() ? "" : ", ") + q.text(0) + "=" + q.text(1);
  return text;
}

struct StoredSummary {
  std::string policy, object, outcome, stop;
  std::int64_t seed = 0;
  double slip_mm = 0.0;
};

StoredSummary stored_summary(const Database& db, std::int64_t index) {
  Statement q(db,
              "SELECT policy, object, outcome, seed, slip_mm, stop_evaluated, stop_justified, "
              "counterfactual_outcome, counterfactual_slip_mm, stop_note FROM trials WHERE "
              "trial_index = ?");
  q.bind(1, index);
  if (!q.step()) throw std::runtime_error(trial_label(index) + ": not in the database");
  StoredSummary s{q.text(0), q.text(1), q.text(2), {}, q.int64(3), q.real(4)};
  if (!q.is_null(5)) {
    if (q.int64(5) == 0) {
      s.stop = "stop not evaluated (" + q.text(9) + ")";
    } else {
      char slip[32];
      std::snprintf(slip, sizeof slip, "%.2f", q.real(8));
      s.stop = std::string("stop ") + (q.int64(6) != 0 ? "justified" : "unjustified") +
               " (the counterfactual without stops: " + q.text(7) + ", slip " + slip + " mm)";
    }
  }
  return s;
}

// Runs the re-runs on up to hardware_concurrency threads; a failure is kept per trial.
struct Rerun {
  sim::TrialRequest request;
  std::optional<sim::TrialResult> result;
  std::string error;
};

void run_in_parallel(std::vector<Rerun>& reruns,
                     const std::function<sim::TrialResult(const sim::TrialRequest&)>& run) {
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < reruns.size(); i = next++) {
      try {
        reruns[i].result = run(reruns[i].request);
      } catch (const std::exception& e) {
        reruns[i].error = e.what();
      }
    }
  };
  const std::size_t threads =
      std::min<std::size_t>(reruns.size(), std::max(1U, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

}  // namespace

bool is_stop_outcome(std::string_view outcome) {
  return outcome == sim::to_string(sim::TrialOutcome::WeakContactStop) ||
         outcome == sim::to_string(sim::TrialOutcome::PressureChangeStop);
}

std::vector<FigureChoice> choose_figure_trials(const Database& db, std::size_t max) {
  std::vector<std::string> policies;  // first appearance
  std::map<std::pair<std::string, int>, std::int64_t> first;
  Statement q(db, "SELECT trial_index, policy, outcome FROM trials ORDER BY trial_index");
  while (q.step()) {
    const std::string policy = q.text(1), outcome = q.text(2);
    if (std::find(policies.begin(), policies.end(), policy) == policies.end())
      policies.push_back(policy);
    const int kind = is_stop_outcome(outcome) ? 0
                     : outcome == "completed" ? 1
                     : outcome == "dropped"   ? 2
                                              : -1;
    if (kind >= 0) first.emplace(std::pair{policy, kind}, q.int64(0));
  }
  static constexpr const char* kKinds[] = {"first stop", "first completed trial", "first drop"};
  std::vector<FigureChoice> chosen;
  for (int kind = 0; kind < 3; ++kind) {
    for (const auto& p : policies) {
      if (chosen.size() >= max) return chosen;
      if (const auto it = first.find({p, kind}); it != first.end())
        chosen.push_back({it->second, std::string(kKinds[kind]) + " of policy " + p});
    }
  }
  return chosen;
}

sim::TrialRequest stored_request(const Database& db, std::int64_t trial_index) {
  Statement t(db, "SELECT scenario, seed, trial_id FROM trials WHERE trial_index = ?");
  t.bind(1, trial_index);
  if (!t.step()) throw std::runtime_error(trial_label(trial_index) + ": not in the database");
  sim::TrialRequest request;
  request.scenario = t.text(0);
  request.seed = static_cast<std::uint64_t>(t.int64(1));
  const std::string id = t.text(2);

  struct Param {
    std::string key, value;
    std::optional<std::int64_t> position;
    bool swept = false;
  };
  std::vector<Param> params;
  Statement p(db, "SELECT key, value, position, swept FROM trial_params WHERE trial_index = ?");
  p.bind(1, trial_index);
  while (p.step()) {
    params.push_back({p.text(0), p.text(1),
                      p.is_null(2) ? std::nullopt : std::optional<std::int64_t>(p.int64(2)),
                      p.int64(3) != 0});
  }
  const bool positioned =
      std::all_of(params.begin(), params.end(), [](const Param& x) { return x.position; });
  if (positioned) {
    std::sort(params.begin(), params.end(),
              [](const Param& a, const Param& b) { return *a.position < *b.position; });
  } else {
    // Version-1 rows keep no order. The plan put the base first (its order is lost: by name
    // here), then the axis keys in axis order, then sorted parents first (stably, by depth).
    // A guess, checked against the stored id below.
    std::map<std::string, std::int64_t> axis_position;
    Statement k(db, "SELECT key, position FROM swept_keys");
    while (k.step()) axis_position[k.text(0)] = k.int64(1);
    auto rank = [&](const Param& x) {
      const auto it = axis_position.find(x.key);
      return std::tuple(x.swept ? 1 : 0, x.swept && it != axis_position.end() ? it->second : 0,
                        x.key);
    };
    std::sort(params.begin(), params.end(),
              [&](const Param& a, const Param& b) { return rank(a) < rank(b); });
    std::stable_sort(params.begin(), params.end(),
                     [](const Param& a, const Param& b) { return depth(a.key) < depth(b.key); });
  }
  for (auto& x : params) request.overrides.emplace_back(std::move(x.key), std::move(x.value));
  if (trial_id(request) != id) {
    throw std::runtime_error(trial_label(trial_index) + ": its stored parameters give trial id " +
                             trial_id(request) + ", not the stored " + id +
                             (positioned ? "" : " (a version-1 database without override order)"));
  }
  return request;
}

std::optional<sim::TrialResult> stored_trial(const Database& db, std::int64_t trial_index) {
  sim::TrialResult r;
  {
    Statement s(db,
                "SELECT time_s, phase, counts_f1, counts_f2, counts_f3, counts_spread, "
                "max_pressure_kpa_f1, max_pressure_kpa_f2, max_pressure_kpa_f3, x_m, y_m, z_m, "
                "qw, qx, qy, qz, tip1_x_m, tip1_y_m, tip1_z_m, tip2_x_m, tip2_y_m, tip2_z_m, "
                "tip3_x_m, tip3_y_m, tip3_z_m FROM trial_series WHERE trial_index = ? "
                "ORDER BY sample");
    s.bind(1, trial_index);
    while (s.step()) {
      sim::SeriesSample x;
      x.time_s = s.real(0);
      x.phase = s.text(1);
      for (std::size_t i = 0; i < x.counts.size(); ++i)
        x.counts[i] = static_cast<std::int32_t>(s.int64(2 + static_cast<int>(i)));
      for (std::size_t f = 0; f < core::kFingerCount; ++f)
        x.max_pressure_kpa[f] = s.real(6 + static_cast<int>(f));
      for (std::size_t i = 0; i < x.object_pose.size(); ++i)
        x.object_pose[i] = s.real(9 + static_cast<int>(i));
      // NULL (a sample stored before schema 4) reads NaN, which series.csv writes as empty.
      for (std::size_t f = 0; f < core::kFingerCount; ++f) {
        for (std::size_t k = 0; k < 3; ++k) {
          const int column = 16 + static_cast<int>(3 * f + k);
          x.fingertip_m[f][k] =
              s.is_null(column) ? std::numeric_limits<double>::quiet_NaN() : s.real(column);
        }
      }
      // Not stored: NaN, which series.csv writes as empty cells.
      x.inner_mass_in_object_m.fill(std::numeric_limits<double>::quiet_NaN());
      r.series.push_back(std::move(x));
    }
  }
  if (r.series.empty()) return std::nullopt;

  Statement t(db,
              "SELECT scenario, object, policy, seed, outcome, stop_finger, goal_error_mm, "
              "slip_mm, contact_breaks_f1, contact_breaks_f2, contact_breaks_f3, "
              "readjustments_f1, readjustments_f2, readjustments_f3, min_pressure_kpa_f1, "
              "min_pressure_kpa_f2, min_pressure_kpa_f3, max_pressure_kpa_f1, "
              "max_pressure_kpa_f2, max_pressure_kpa_f3, sim_time_s, params_json FROM trials "
              "WHERE trial_index = ? AND outcome <> 'error'");
  t.bind(1, trial_index);
  if (!t.step()) return std::nullopt;
  r.scenario = t.text(0);
  r.object = t.text(1);
  r.policy = t.text(2);
  r.seed = static_cast<std::uint64_t>(t.int64(3));
  r.outcome = parse_enum<sim::TrialOutcome>(t.text(4), "outcome");
  r.stop_finger = t.is_null(5) ? 0 : static_cast<int>(t.int64(5));
  r.metrics.goal_error_mm = t.real(6);
  r.metrics.slip_mm = t.real(7);
  for (std::size_t f = 0; f < core::kFingerCount; ++f) {
    const int c = static_cast<int>(f);
    r.metrics.contact_breaks[f] = static_cast<int>(t.int64(8 + c));
    r.metrics.readjustments[f] = static_cast<int>(t.int64(11 + c));
    r.metrics.min_pressure_kpa[f] = t.real(14 + c);
    r.metrics.max_pressure_kpa[f] = t.real(17 + c);
  }
  r.sim_time_s = t.real(20);
  r.params = nlohmann::json::parse(t.text(21), nullptr, false);
  if (r.params.is_discarded()) r.params = nlohmann::json::object();

  Statement e(db,
              "SELECT time_s, frame_seq, waypoint, finger, action, reason, pressure_kpa_f1, "
              "pressure_kpa_f2, pressure_kpa_f3, value FROM trial_events WHERE trial_index = ? "
              "ORDER BY event");
  e.bind(1, trial_index);
  while (e.step()) {
    core::Event ev;
    ev.time_s = e.real(0);
    ev.seq = static_cast<std::uint64_t>(e.int64(1));
    ev.waypoint = static_cast<std::uint32_t>(e.int64(2));
    ev.finger = static_cast<int>(e.int64(3));
    ev.action = parse_enum<core::Action>(e.text(4), "action");
    ev.reason = parse_enum<core::Reason>(e.text(5), "reason");
    for (std::size_t f = 0; f < core::kFingerCount; ++f)
      ev.pressures_kpa[f] = e.real(6 + static_cast<int>(f));
    ev.value = e.real(9);
    r.events.push_back(ev);
  }
  return r;
}

std::vector<Figure> write_figures(const std::filesystem::path& db_path,
                                  const std::filesystem::path& out_dir,
                                  const FigureOptions& options, std::string& warning) {
  std::vector<Figure> figures;
  if (!options.enabled) return figures;
  auto note = [&](const std::string& problem) {
    warning += (warning.empty() ? "" : "; ") + problem;
  };
  auto store = ResultsStore::open(db_path);
  const Database& db = store.database();

  std::vector<FigureChoice> chosen;
  if (options.trials.empty()) {
    chosen = choose_figure_trials(db, options.max_trials);
  } else {
    for (const auto index : options.trials) chosen.push_back({index, "chosen"});
  }

  struct Pending {
    FigureChoice choice;
    StoredSummary stored;
    std::optional<sim::TrialResult> result;  // the stored series
    std::size_t rerun = 0;                   // index into reruns when re-run
  };
  std::vector<Pending> pending;
  std::vector<Rerun> reruns;
  for (const auto& c : chosen) {
    try {
      Pending p{c, stored_summary(db, c.trial_index), stored_trial(db, c.trial_index), 0};
      if (p.stored.outcome == "error") {
        note(trial_label(c.trial_index) + " has no results (outcome error): no figure");
        continue;
      }
      if (!p.result) {
        p.rerun = reruns.size();
        reruns.push_back({stored_request(db, c.trial_index), std::nullopt, {}});
        reruns.back().request.record_series = true;
        reruns.back().request.record_replay = true;  // the 3-D replay page beside the figure
      }
      pending.push_back(std::move(p));
    } catch (const std::exception& e) {
      note(std::string(e.what()) + ": no figure");
    }
  }
  std::function<sim::TrialResult(const sim::TrialRequest&)> rerun = options.rerun;
  if (!rerun) rerun = sim::run_trial;
  run_in_parallel(reruns, rerun);

  std::vector<std::string> command{
      options.python.string(),
      (options.script.empty() ? default_figure6_script() : options.script).string()};
  for (auto& p : pending) {
    const auto index = p.choice.trial_index;
    Figure f;
    f.trial_index = index;
    std::string source = "series as stored by the sweep";
    if (!p.result) {
      Rerun& r = reruns[p.rerun];
      if (!r.result) {
        note(trial_label(index) + ": the re-run threw: " + r.error);
        continue;
      }
      p.result = std::move(r.result);
      const auto outcome = std::string(sim::to_string(p.result->outcome));
      f.rerun_matches =
          outcome == p.stored.outcome && p.result->metrics.slip_mm == p.stored.slip_mm;
      source = f.rerun_matches
                   ? "re-run from its stored parameters and seed; it reproduced the stored "
                     "outcome and slip exactly"
                   : "re-run from its stored parameters and seed, but the re-run ended " + outcome +
                         " where the database says " + p.stored.outcome +
                         " (another simulator build, or a database of fake trials)";
      if (!f.rerun_matches) note(trial_label(index) + ": the re-run differs from the stored trial");
    }
    const auto folder = out_dir / "figures" / ("trial-" + std::to_string(index));
    std::filesystem::remove(folder / "figure.png");
    std::filesystem::remove(folder /
                            "replay.html");  // a page from an earlier report is not this one
    write_trial_folder(folder, *p.result);
    const std::string replay = write_figure_replay(folder);
    if (std::filesystem::exists(folder / "replay.html"))
      f.replay = "figures/trial-" + std::to_string(index) + "/replay.html";
    command.push_back(folder.string());
    f.file = "figures/trial-" + std::to_string(index) + "/figure.png";
    f.title = "Trial " + std::to_string(index) + ": " + p.stored.policy + ", " + p.stored.object +
              ", " + p.stored.outcome;
    const std::string params = swept_params(db, index);
    f.caption = (p.choice.why == "chosen" ? std::string("Chosen trial") : "The " + p.choice.why) +
                " (seed " + std::to_string(p.stored.seed) + (params.empty() ? "" : ", " + params) +
                "). " + (p.stored.stop.empty() ? "" : "Its " + p.stored.stop + ". ") +
                "Series: " + source + ". Files: series.csv and summary.json beside the figure." +
                replay;
    figures.push_back(std::move(f));
  }
  if (figures.empty()) return figures;
  const int status = run_program(command);
  std::vector<Figure> drawn;
  for (auto& f : figures) {
    if (std::filesystem::exists(out_dir / f.file)) {
      drawn.push_back(std::move(f));
    } else {
      note(trial_label(f.trial_index) + ": " + command[1] + " drew no figure (exit status " +
           std::to_string(status) + ")");
    }
  }
  return drawn;
}

}  // namespace fingerbench::bench
