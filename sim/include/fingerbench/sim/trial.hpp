#pragma once
// One trial of the paper's procedure in simulation: build a fresh world from a scenario, close the
// hand to form the grasp, lift, run the planner's trajectory through a policy at the tactile rate,
// hold; judge the outcome from physics ground truth. Sweeps are many of these.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "fingerbench/core/events.hpp"
#include "fingerbench/core/policy.hpp"
#include "fingerbench/core/task_loop.hpp"
#include "fingerbench/core/types.hpp"
#include "fingerbench/core/waypoints.hpp"
#include "fingerbench/sim/replay.hpp"

namespace fingerbench::sim {

class Scene;
class SimHand;

// Fault: the hand reported a fault (e.g. a value out of range) and the task ended safely.
enum class TrialOutcome { Completed, WeakContactStop, PressureChangeStop, Dropped, Timeout, Fault };
const char* to_string(TrialOutcome o);  // "completed", "weak_contact_stop", ...

struct TrialMetrics {
  double goal_error_mm = 0.0;  // object position error at the end vs the desired final pose
  double slip_mm = 0.0;        // object motion relative to the fingertips over the task
  std::array<int, core::kFingerCount> contact_breaks{};
  std::array<int, core::kFingerCount> readjustments{};
  core::FingerValues min_pressure_kpa{};
  core::FingerValues max_pressure_kpa{};
  // Each finger's friction-cone use on the object as the task starts (HandContactForces::
  // cone_use): how much of its friction the grasp already spends before the path moves.
  core::FingerValues cone_use_at_start{};
};

// One row of the 30 Hz series.
struct SeriesSample {
  double time_s = 0.0;
  core::MotorCounts counts{};
  core::MotorCounts target_counts{};  // the puck targets (planner + readjustment offsets)
  core::FingerValues max_pressure_kpa{};
  std::array<double, 7> object_pose{};  // x y z (m) qw qx qy qz, world frame
  // Ground truth beside the sensor: Bullet's normal force of each finger's proximal and distal
  // link on the object, and each finger's torque limit (what readjustments raise).
  core::FingerValues proximal_force_n{};
  core::FingerValues distal_force_n{};
  core::FingerValues cone_use{};  // HandContactForces::cone_use
  core::FingerValues torque_limit_nm{};
  // The first inner mass's centre in the object frame (m): where the paper's lead ball is.
  // NaN for objects without one.
  std::array<double, 3> inner_mass_in_object_m{};
  // Each fingertip's position (Scene::fingertip_pose), world frame (m): what the object's slip is
  // measured against. A sweep's database keeps none: series read back from it hold NaN.
  std::array<std::array<double, 3>, core::kFingerCount> fingertip_m{};
  std::string phase;  // "close", "lift", "task", "hold"
};

struct TrialResult {
  std::string scenario;
  std::string object;
  std::string policy;
  std::uint64_t seed = 0;
  nlohmann::json params;  // every parameter in force, physics settings, versions
  TrialOutcome outcome = TrialOutcome::Timeout;
  int stop_finger = 0;  // 1..3, 0 = none (null in JSON)
  TrialMetrics metrics;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double physics_wall_s = 0.0;  // wall time spent inside Bullet's stepSimulation
  // The framework's share, by part (not in summary.json: wall times differ between runs).
  double tactile_wall_s = 0.0;       // the tactile model and sensor at the tactile rate
  double planner_wall_s = 0.0;       // default set-up, nominal grasp, the plan (during the task)
  std::vector<SeriesSample> series;  // filled when requested
  std::vector<core::Event> events;   // every decision event
  ReplayRecording replay;            // filled when requested (TrialRequest::record_replay)
};

nlohmann::json summary_json(const TrialResult& r);  // the summary.json document

// The task phase (step 4) of a live trial, for a caller that paces it itself
// (TrialRequest::task_driver): the grasped, lifted scene, the hand, the policy, the trajectory
// (planned as it is read: core::all_waypoints plans it whole) and the trial's event sink.
// after_tick(outcome) does the trial's per-tick bookkeeping and returns false once the object
// has dropped (physics ground truth).
struct TaskPhase {
  Scene& scene;
  SimHand& hand;
  core::Policy& policy;
  core::Waypoints& trajectory;
  core::EventSink& events;
  core::TaskConfig config;
  std::function<bool(const core::TaskOutcome&)> after_tick;
  double object_z_before_lift_m = 0.0;  // world z of the object when the lift started
};
struct TaskPhaseResult {
  core::TaskOutcome outcome;
  bool dropped = false;
};
// The trial's own driver: a core::TaskLoop at the tactile rate, physics stepped in between.
TaskPhaseResult run_task_phase_simulated(TaskPhase& phase);

// What a sweep (or the CLI) asks for: a scenario by name (scenarios/NAME.yaml) or path, `--set`
// overrides applied in order (keys such as "object.mass", "policy", "sensor.noise_std_kpa"), a
// seed.
struct TrialRequest {
  std::string scenario;
  std::vector<std::pair<std::string, std::string>> overrides;
  std::uint64_t seed = 0;
  bool record_series = false;
  // The 3-D replay (replay.hpp) at the tactile rate: link, object and inner-mass poses, every
  // tactel's pressure. Does not change the trial.
  bool record_replay = false;
  // Optional: runs the task phase instead of run_task_phase_simulated (`fingerbench loop-timing`
  // paces it in real time, benchmarks time the grasp's physics steps). Empty = the normal trial.
  std::function<TaskPhaseResult(TaskPhase&)> task_driver;
};

// Runs one trial in a fresh world. Throws (with file, line, key) on an invalid scenario.
TrialResult run_trial(const TrialRequest& request);

}  // namespace fingerbench::sim
