// The paper's procedure in simulation (section 5): pre-shape the spread, close the hand on the
// object standing on the table, lift with the arm, run the planner's trajectory through the
// policy at the tactile rate, hold, and judge the outcome from physics ground truth.
#include "fingerbench/sim/trial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include <LinearMath/btScalar.h>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/core/policy_registry.hpp"
#include "fingerbench/core/task_loop.hpp"
#include "fingerbench/core/waypoints.hpp"
#include "fingerbench/sim/planned_ramp.hpp"
#include "fingerbench/sim/planner.hpp"
#include "fingerbench/sim/scenario.hpp"
#include "fingerbench/sim/sim_clock.hpp"
#include "fingerbench/sim/sim_hand.hpp"
#include "fingerbench/sim/trial_recorder.hpp"

namespace fingerbench::sim {
namespace {

namespace kin = core::kinematics;

constexpr double kRetargetSettleS = 0.1;  // three tactile frames

// Lowest point of the object's primitives in world z (cylinders and capsules exactly, boxes by
// their corners), so that the table can be put right under the object.
double lowest_point_z(const objects::ObjectSpec& object, const Eigen::Isometry3d& pose) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const objects::Primitive& p : object.outer_surface()) {
    const Eigen::Isometry3d w = pose * p.pose;
    const double cz = w.translation().z();
    const Eigen::Vector3d axis = w.linear().col(2);
    const double r = p.size.x();
    switch (p.kind) {
      case objects::ShapeKind::Sphere:
        lowest = std::min(lowest, cz - r);
        break;
      case objects::ShapeKind::Cylinder:
        lowest = std::min(lowest, cz - 0.5 * p.size.z() * std::abs(axis.z()) -
                                      r * std::sqrt(std::max(0.0, 1.0 - axis.z() * axis.z())));
        break;
      case objects::ShapeKind::Capsule:
        lowest = std::min(lowest, cz - 0.5 * p.size.z() * std::abs(axis.z()) - r);
        break;
      case objects::ShapeKind::Box: {
        const Eigen::Vector3d half = 0.5 * p.size;
        const double extent = (w.linear().row(2).cwiseAbs() * half)(0);
        lowest = std::min(lowest, cz - extent);
        break;
      }
    }
  }
  return lowest;
}

Eigen::Vector3d tip_centroid(const Scene& scene) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int f = 1; f <= core::kFingerCount; ++f) c += scene.fingertip_pose(f).translation();
  return c / 3.0;
}

// Object position relative to the fingertip centroid, in the palm frame: what slip changes.
Eigen::Vector3d object_relative_to_tips(const Scene& scene) {
  const Eigen::Isometry3d palm = scene.hand().palm_pose();
  return palm.linear().transpose() * (scene.object_pose().translation() - tip_centroid(scene));
}

// The same quantity as the planner predicts it at a waypoint (rigid, nominal).
Eigen::Vector3d planned_relative_to_tips(const HandConfig& hand, const PlanWaypoint& w) {
  const kin::JointAngles q = kin::joint_angles(w.counts);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int f = 1; f <= core::kFingerCount; ++f)
    c += kin::fingertip_pose(hand.geometry, f, q).translation();
  return w.object_pose.translation() - c / 3.0;
}

std::vector<std::string> override_texts(const TrialRequest& r) {
  std::vector<std::string> out;
  out.reserve(r.overrides.size());
  for (const auto& [k, v] : r.overrides) out.push_back(k + "=" + v);
  return out;
}

}  // namespace

const char* to_string(TrialOutcome o) {
  switch (o) {
    case TrialOutcome::Completed:
      return "completed";
    case TrialOutcome::WeakContactStop:
      return "weak_contact_stop";
    case TrialOutcome::PressureChangeStop:
      return "pressure_change_stop";
    case TrialOutcome::Dropped:
      return "dropped";
    case TrialOutcome::Timeout:
      return "timeout";
    case TrialOutcome::Fault:
      return "fault";
  }
  return "?";
}

TaskPhaseResult run_task_phase_simulated(TaskPhase& phase) {
  SimClock clock(phase.scene);
  core::TaskLoop loop(phase.hand, phase.policy, phase.trajectory, phase.events, phase.config);
  loop.start(clock.now_s());
  TaskPhaseResult result;
  while (loop.tick(clock.now_s())) {
    if (!phase.after_tick(loop.outcome())) {
      result.dropped = true;
      break;
    }
    clock.sleep_until(loop.next_tick_s());
  }
  result.outcome = loop.outcome();
  return result;
}

TrialResult run_trial(const TrialRequest& request) {
  const auto wall_start = std::chrono::steady_clock::now();
  Scenario s = load_scenario(request.scenario, override_texts(request));
  s.sensor.seed = derive_seed(request.seed, 1);
  s.planner_errors.seed = derive_seed(request.seed, 2);
  const std::unique_ptr<core::Policy> policy =
      core::make_policy(s.policy, s.thresholds, s.policy_params);

  // Where the object sits in the hand, the spread and the path: the planner's defaults unless the
  // scenario says otherwise.
  HandConfig hand_config;
  hand_config.drive.default_torque_limit_nm = s.hand.grasp_torque_nm;
  hand_config.drive.breakaway_torque_nm = s.hand.breakaway_torque_nm;
  hand_config.drive.max_torque_limit_nm = s.hand.max_torque_nm;
  hand_config.drive.stiffness_nm_per_rad = s.hand.stiffness_nm_per_rad;
  hand_config.drive.worm_holding_torque_nm = s.hand.worm_holding_torque_nm;
  hand_config.drive.integral_time_s = s.hand.integral_time_s;
  hand_config.drive.torque_units_per_nm = s.hand.torque_units_per_nm;
  hand_config.mount = Eigen::Isometry3d::Identity();
  hand_config.mount.linear() = presentation_rotation(s.hand.presentation);
  hand_config.mount.translation() = Eigen::Vector3d(0.0, 0.0, 0.25);
  const auto planner_start = std::chrono::steady_clock::now();
  // The default path is probed from the default place (before the scenario's own), and only
  // when the scenario has no path.
  PlanSetup setup = default_placement(s.object, hand_config.geometry, s.hand.spread_rad);
  setup.path = s.path ? *s.path : default_path(s.object, hand_config.geometry, setup);
  if (s.grasp.object_in_palm_m) setup.object_pose.translation() = *s.grasp.object_in_palm_m;
  PlannerOptions planner_options;
  planner_options.hand = hand_config.geometry;
  planner_options.squeeze_m = s.planner_squeeze_m;
  planner_options.on_unreachable = UnreachablePolicy::Truncate;
  const core::MotorCounts touch =
      nominal_grasp(s.object, setup.object_pose, setup.spread_rad, planner_options);
  double planner_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - planner_start).count();

  SceneConfig scene_config;
  scene_config.physics = s.physics;
  scene_config.table = s.table;
  scene_config.hand = hand_config;
  scene_config.object = s.object;
  scene_config.object_pose = hand_config.mount * setup.object_pose;
  scene_config.table.top_z_m = lowest_point_z(s.object, scene_config.object_pose);
  scene_config.table.centre_x_m = scene_config.object_pose.translation().x();
  scene_config.table.centre_y_m = scene_config.object_pose.translation().y();
  Scene scene(scene_config);
  SimHandConfig sim_hand_config;
  sim_hand_config.layout = s.hand.layout == LayoutChoice::Pps ? core::TactileLayout::pps_robotouch()
                                                              : core::TactileLayout::bh8_280();
  sim_hand_config.tactile.sensor = s.sensor;
  sim_hand_config.tactile.layer = s.tactile_layer;
  sim_hand_config.tactile_rate_hz = s.task.tactile_rate_hz;
  SimHand hand(scene, sim_hand_config);
  SimClock clock(scene);
  TrialRecorder recorder(scene, hand, request.record_series, s.task.tactile_rate_hz,
                         request.record_replay);

  // 1. Pre-shape the spread with the fingers open, then close as a BH8-280 does (towards CT): each
  //    finger stalls on the object at its torque limit, wherever the object settles.
  core::MotorCounts target{0, 0, 0, touch[3]};
  recorder.set_phase("close");
  hand.command_positions(target);
  clock.sleep_until(scene.time_s() + 0.4);
  for (int f = 0; f < core::kFingerCount; ++f)
    target[static_cast<std::size_t>(f)] = kin::kCloseTargetCounts;
  hand.command_positions(target);
  clock.sleep_until(scene.time_s() + s.grasp.close_time_s + s.grasp.settle_time_s);

  // 2. Lift with the arm.
  const double start_z = scene.object_pose().translation().z();
  recorder.set_phase("lift");
  scene.hand().move_wrist_by(Eigen::Vector3d(0.0, 0.0, s.lift.height_m), s.lift.speed_m_s);
  while (scene.hand().wrist_moving() && scene.time_s() < 60.0)
    clock.sleep_until(scene.time_s() + 0.05);
  clock.sleep_until(scene.time_s() + s.lift.settle_time_s);
  const double lifted_z = scene.object_pose().translation().z();
  // An object that did not follow the hand up (left on the table) was never held.
  const bool left_behind = lifted_z - start_z < 0.5 * s.lift.height_m;
  // The host reads where the fingers stalled and streams the plan from there, each finger's
  // target close_overshoot_counts past its contact, so that the saturated pucks keep squeezing
  // with their limits (grasp-physics.md section 1.4, step 5) and the planner's errors eat into
  // that margin. A finger that broke away (a host sees it as OWD does, P - 2.5 JP > 9500, in
  // barrett-hand.md section 1.2) keeps its close target: its counts are its motor's, which then
  // follow the distal (section 1.4), and a free distal would close a band's worth and let the
  // puck stop pushing, while at CT the clutch keeps the proximal pressed with the breakaway torque.
  const core::MotorCounts stalled = hand.positions();
  const auto overshoot = static_cast<std::int32_t>(s.grasp.overshoot_counts(s.hand));
  for (int f = 0; f < core::kFingerCount; ++f) {
    const auto i = static_cast<std::size_t>(f);
    target[i] = scene.hand().broken_away(f + 1)
                    ? kin::kCloseTargetCounts
                    : std::min(stalled[i] + overshoot, kin::kCloseTargetCounts);
  }
  hand.command_positions(target);
  // Let the fingers settle on the new targets, so that the policy's first frame (its reference
  // for pressure changes) shows the grasp the task starts from.
  clock.sleep_until(scene.time_s() + kRetargetSettleS);

  // 3. Plan from the grasp as it is: the commanded counts and the object's measured pose.
  Grasp grasp;
  grasp.counts = target;
  grasp.object_pose = s.plan_from_measured_pose
                          ? scene.hand().palm_pose().inverse() * scene.object_pose()
                          : setup.object_pose;
  // An object the hand did not lift is not planned for (the planner, starting from where it
  // lies, would rightly find no grasp): the trial is a drop, with no task.
  const bool held_after_lift = !left_behind && scene.any_finger_touching();
  const auto plan_start = std::chrono::steady_clock::now();
  // The planner plans step 0 here and the rest as the task reaches it (PlannedRamp).
  std::optional<PathPlanner> planner;
  std::string not_planned = "not planned: the object was not lifted";
  if (held_after_lift) {
    try {
      planner.emplace(s.object, grasp, setup.path, planner_options, s.planner_errors);
    } catch (const PlanError& e) {
      // The grasp itself is infeasible for the planner (a finger cannot touch the object where
      // it now lies): nothing to execute, the hand holds the grasp as it is.
      if (e.step() != 0) throw;
      not_planned = std::string("not planned: ") + e.what();
    }
  }
  planner_wall_s +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - plan_start).count();
  const int planned_steps = planner ? std::max(1, planner->plan().planned_steps) : 1;
  const int executed_steps = s.executed_steps > 0 ? s.executed_steps : planned_steps;
  core::SpanWaypoints no_trajectory;
  std::optional<PlannedRamp> ramp;
  if (planner) ramp.emplace(*planner, executed_steps);
  core::Waypoints& trajectory = ramp ? static_cast<core::Waypoints&>(*ramp) : no_trajectory;

  // 4. The task: the policy at the tactile rate, physics in between.
  recorder.set_phase("task");
  const Eigen::Vector3d relative_start = object_relative_to_tips(scene);
  core::TaskConfig task_config;
  task_config.tactile_rate_hz = s.task.tactile_rate_hz;
  task_config.timeout_s = s.task.timeout_s;
  task_config.max_torque_nm = s.hand.max_torque_nm;
  const double task_start_s = scene.time_s();
  recorder.begin_task();
  const auto held_after_tick = [&](const core::TaskOutcome& so_far) {
    recorder.after_tick(so_far);
    const bool dropped_now =
        scene.object_pose().translation().z() < lifted_z - s.task.drop_distance_m ||
        !scene.any_finger_touching();
    return !dropped_now;
  };
  TaskPhase phase{scene,    hand,        *policy,         trajectory,
                  recorder, task_config, held_after_tick, start_z};
  TaskPhaseResult task;
  if (!held_after_lift)
    task.dropped = true;
  else
    task = request.task_driver ? request.task_driver(phase) : run_task_phase_simulated(phase);
  bool dropped = task.dropped || left_behind;
  const double task_end_s = scene.time_s();
  // The plan as far as the task took it (PathPlanner::plan; the rest was never planned).
  if (planner) planner_wall_s += planner->steps_wall_s();
  const Plan plan = planner
                        ? std::move(*planner).release()
                        : Plan{.waypoints = {PlanWaypoint{grasp.counts, grasp.object_pose, {}, {}}},
                               .truncated = true,
                               .truncation = not_planned};
  const core::TaskOutcome& outcome = task.outcome;

  // 5. Hold still, then judge from ground truth.
  recorder.set_phase("hold");
  hand.make_safe();
  clock.sleep_until(scene.time_s() + s.task.hold_time_s);
  if (scene.object_pose().translation().z() < lifted_z - s.task.drop_distance_m ||
      !scene.any_finger_touching())
    dropped = true;

  TrialResult r;
  r.scenario = s.name;
  r.object = s.object.name;
  r.policy = s.policy;
  r.seed = request.seed;
  if (dropped)
    r.outcome = TrialOutcome::Dropped;
  else {
    switch (outcome.end) {
      case core::TaskEnd::Completed:
        r.outcome = TrialOutcome::Completed;
        break;
      case core::TaskEnd::WeakContactStop:
        r.outcome = TrialOutcome::WeakContactStop;
        break;
      case core::TaskEnd::PressureChangeStop:
        r.outcome = TrialOutcome::PressureChangeStop;
        break;
      case core::TaskEnd::Fault:
        r.outcome = TrialOutcome::Fault;
        break;
      default:
        r.outcome = TrialOutcome::Timeout;
        break;
    }
    r.stop_finger = outcome.finger;
  }
  const std::size_t done =
      std::min(static_cast<std::size_t>(std::floor(static_cast<double>(outcome.waypoints_done) *
                                                   planned_steps / executed_steps)),
               plan.waypoints.size() - 1);
  const Eigen::Isometry3d object_in_palm = scene.hand().palm_pose().inverse() * scene.object_pose();
  // The goal is the end of the desired path, even when the planner could not reach it.
  const Eigen::Vector3d goal = grasp.object_pose.translation() + setup.path.translation_m;
  r.metrics.goal_error_mm = 1e3 * (object_in_palm.translation() - goal).norm();
  const Eigen::Vector3d planned_change =
      planned_relative_to_tips(hand_config, plan.waypoints[done]) -
      planned_relative_to_tips(hand_config, plan.waypoints[0]);
  r.metrics.slip_mm =
      1e3 * ((object_relative_to_tips(scene) - relative_start) - planned_change).norm();
  for (std::size_t f = 0; f < core::kFingerCount; ++f)
    r.metrics.readjustments[f] = static_cast<int>(outcome.readjustments[f]);
  recorder.fill_metrics(r.metrics);

  r.params = scenario_params_json(s);
  r.params["seed"] = request.seed;
  r.params["overrides"] = override_texts(request);
  r.params["plan"] = {{"planned_steps", plan.planned_steps},
                      {"executed_steps", executed_steps},
                      {"trajectory_waypoints", trajectory.known_count()},
                      {"planned_through", plan.planned_through},
                      {"truncated", plan.truncated},
                      {"truncation", plan.truncation},
                      {"waypoints_executed", done},
                      {"spread_rad", setup.spread_rad}};
  r.params["timeline"] = {{"task_start_s", task_start_s}, {"task_end_s", task_end_s}};
  r.params["versions"] = {{"fingerbench", FINGERBENCH_VERSION},
                          {"bullet", BT_BULLET_VERSION},
                          {"bullet_double_precision", sizeof(btScalar) == sizeof(double)},
                          {"compiler", __VERSION__}};
  r.sim_time_s = scene.time_s();
  r.physics_wall_s = scene.stepping_wall_s();
  r.tactile_wall_s = hand.tactile_wall_s();
  r.planner_wall_s = planner_wall_s;
  r.events = recorder.take_events();
  r.series = recorder.take_series();
  r.replay = recorder.take_replay();
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

nlohmann::json summary_json(const TrialResult& r) {
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["object"] = r.object;
  j["policy"] = r.policy;
  j["seed"] = r.seed;
  j["params"] = r.params;
  j["outcome"] = to_string(r.outcome);
  j["stop_finger"] = r.stop_finger == 0 ? nlohmann::json(nullptr) : nlohmann::json(r.stop_finger);
  const TrialMetrics& m = r.metrics;
  j["metrics"] = {
      {"goal_error_mm", m.goal_error_mm},        {"slip_mm", m.slip_mm},
      {"contact_breaks", m.contact_breaks},      {"readjustments", m.readjustments},
      {"min_pressure_kpa", m.min_pressure_kpa},  {"max_pressure_kpa", m.max_pressure_kpa},
      {"cone_use_at_start", m.cone_use_at_start}};
  j["events"] = r.events.size();
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;  // the only field that differs between identical runs
  return j;
}

}  // namespace fingerbench::sim
