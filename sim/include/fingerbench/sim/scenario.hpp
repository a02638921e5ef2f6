#pragma once
// A trial scenario as data: scenarios/NAME.yaml (schema in scenarios/README.md) plus `--set`
// overrides. Every parameter a trial uses lives here, so summary.json and the results database
// can record exactly what was in force. Loading validates everything (io::ConfigError with
// FILE:LINE:COL and the key) before any world is built.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "fingerbench/core/baseline_policies.hpp"
#include "fingerbench/core/thresholds.hpp"
#include "fingerbench/objects/object_spec.hpp"
#include "fingerbench/sim/hand_config.hpp"
#include "fingerbench/sim/physics_config.hpp"
#include "fingerbench/sim/planner.hpp"
#include "fingerbench/sim/sensor_model.hpp"
#include "fingerbench/sim/tactile_model.hpp"

namespace fingerbench::sim {

enum class LayoutChoice { Pps, Bh8280 };
// How the arm presents the hand to the object on the table. Side: palm normal horizontal, the
// palm's x up (a standing object between F1/F2 and F3, F1 below F2, as in the paper's cylinder
// task). SideF3Up: palm normal horizontal, the palm's y up (F3 above, F1 and F2 level; at a 60 deg
// spread no finger closes towards the table). Top: palm down, the fingers wrap the upper half.
enum class Presentation { Side, SideF3Up, Top };
const char* to_string(Presentation p);
// The palm's axes in the world (columns) for a presentation.
Eigen::Matrix3d presentation_rotation(Presentation p);

struct HandSetup {
  LayoutChoice layout = LayoutChoice::Pps;
  Presentation presentation = Presentation::Side;
  std::optional<double> spread_rad;  // default: the planner's default for the object
  double grasp_torque_nm = 0.35;     // torque limit of every finger while closing and lifting
  double breakaway_torque_nm = 1.5;  // TorqueSwitch threshold at the proximal joint
  // The drive's ceiling, one for every scenario (hand_config.hpp says where it comes from).
  double max_torque_nm = FingerDriveConfig{}.max_torque_limit_nm;
  double stiffness_nm_per_rad = FingerDriveConfig{}.stiffness_nm_per_rad;  // puck PID gain
  // The worm's static friction against back-driving (hand_config.hpp); 0 = back-drivable.
  double worm_holding_torque_nm = FingerDriveConfig{}.worm_holding_torque_nm;
  double integral_time_s = FingerDriveConfig{}.integral_time_s;  // puck PID; 0 = a P loop
  double torque_units_per_nm = 160.0;  // the puck's MT units per N*m (IPNM/125); 0 = continuous
};

struct GraspSetup {
  std::optional<Eigen::Vector3d> object_in_palm_m;  // default: the planner's default pose
  double close_time_s = 1.5;                        // fingers close on the object
  double settle_time_s = 0.3;                       // before the lift, pressures settle
  // After the lift each finger is retargeted this far past where it stalled (the squeeze margin).
  // Default: the drive's proportional band at its ceiling (max_torque_nm / stiffness, ~980 counts),
  // so a blocked finger saturates at any limit without waiting for the PID's integral.
  std::optional<double> close_overshoot_counts;
  double overshoot_counts(const HandSetup& hand) const;
};

struct LiftSetup {
  double height_m = 0.05;
  double speed_m_s = 0.05;
  double settle_time_s = 0.5;  // after the lift, before the task starts
};

struct TaskSetup {
  double tactile_rate_hz = 30.0;
  double timeout_s = 120.0;
  double hold_time_s = 1.0;       // after the task ends, before judging
  double drop_distance_m = 0.03;  // object this far below its lifted height = dropped
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source;          // file it came from
  std::string effective_yaml;  // the document after overrides (provenance)
  objects::ObjectSpec object;
  // The scenario's own changes to the catalogue object ("key=value", applied before --set
  // object.KEY overrides), e.g. a ball start position; kept for provenance.
  std::vector<std::string> object_overrides;
  std::string policy = "paper";
  core::Thresholds thresholds;
  // `thresholds_file:` (e.g. one written by `fingerbench learn`): its thresholds replace the
  // scenario's `thresholds:` section. Empty when not given.
  std::string thresholds_file;
  core::PolicyParams policy_params;
  HandSetup hand;
  GraspSetup grasp;
  LiftSetup lift;
  std::optional<ObjectPath> path;  // default: the planner's default path for the object
  // Waypoints executed (one per tactile frame, readjustments aside): the planner's waypoints, at
  // its own resolution (path->max_step_m / max_step_rad), are executed as linear ramps of motor
  // counts spread over this many frames, as the slopes of the paper's Figure 6a. 0 = one frame
  // per planned waypoint.
  int executed_steps = 0;
  PlannerErrorModel planner_errors;  // seed is set from the trial seed
  double planner_squeeze_m = 0.0;
  // Where the planner believes the object is at the grasp: where the physics put it after the
  // lift (measured), or where the grasp was planned (nominal: the idealised geometric planner,
  // which knows nothing of the shift of the object while the fingers closed).
  bool plan_from_measured_pose = true;
  SensorModelConfig sensor;      // seed is set from the trial seed
  CompliantLayer tactile_layer;  // the pads' compliant layer (shape of the pressure profile)
  PhysicsConfig physics;
  TableConfig table;
  TaskSetup task;
};

// Directory of the named scenarios: $FINGERBENCH_DATA_DIR/scenarios, else the source tree's.
std::filesystem::path scenario_directory();
std::vector<std::string> scenario_names();

// NAME (a file in scenario_directory()) or a path to a .yaml file. Overrides are "key=value"
// texts: "object=NAME" picks another object, "object.KEY=V" changes the object's own fields, any
// other key addresses the scenario document ("policy=pi", "sensor.noise_std_kpa=0.5",
// "thresholds.F3.safety_kpa=12"). Throws io::ConfigError.
Scenario load_scenario(const std::string& name_or_path,
                       std::span<const std::string> overrides = {});

// Every parameter in force, as JSON (summary.json "params").
nlohmann::json scenario_params_json(const Scenario& s);

}  // namespace fingerbench::sim
