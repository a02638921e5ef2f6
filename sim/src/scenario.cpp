#include "fingerbench/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/core/policy_registry.hpp"
#include "fingerbench/io/config.hpp"
#include "fingerbench/io/thresholds_file.hpp"
#include "fingerbench/objects/catalogue.hpp"

namespace fingerbench::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

core::FingerThresholds read_finger(const io::ConfigMap& m) {
  core::FingerThresholds f;
  f.readjust_kpa = m.non_negative("readjust_kpa");
  f.safety_kpa = m.non_negative("safety_kpa");
  f.change_kpa = m.positive("change_kpa");
  return f;
}

core::Thresholds read_scenario_thresholds(const io::ConfigMap& m) {
  core::Thresholds t;
  static constexpr std::string_view kFingers[] = {"F1", "F2", "F3"};
  for (std::size_t f = 0; f < 3; ++f) t.finger[f] = read_finger(m.mapping(kFingers[f]));
  t.max_readjustments = static_cast<int>(m.integer("max_readjustments", 10, 0, 1000));
  t.torque_increment_nm = m.non_negative("torque_increment_nm", 0.02);
  t.contact_floor_kpa = m.non_negative("contact_floor_kpa", 1.0);
  if (const std::string e = core::threshold_error(t); !e.empty()) m.value().fail(e);
  return t;
}

core::PolicyParams read_policy_params(const std::optional<io::ConfigMap>& m) {
  core::PolicyParams p;
  if (!m) return p;
  p.squeeze_torque_nm = m->positive("squeeze_torque_nm", p.squeeze_torque_nm);
  p.pi_kp_nm_per_kpa = m->non_negative("pi_kp_nm_per_kpa", p.pi_kp_nm_per_kpa);
  p.pi_ki_nm_per_kpa_s = m->non_negative("pi_ki_nm_per_kpa_s", p.pi_ki_nm_per_kpa_s);
  p.pi_min_torque_nm = m->non_negative("pi_min_torque_nm", p.pi_min_torque_nm);
  p.pi_max_torque_nm = m->positive("pi_max_torque_nm", p.pi_max_torque_nm);
  p.rebaseline_settle_frames =
      static_cast<int>(m->integer("rebaseline_settle_frames", p.rebaseline_settle_frames, 1, 1000));
  p.rebaseline_max = static_cast<int>(m->integer("rebaseline_max", p.rebaseline_max, 0, 100));
  p.centroid_shift_tactels = m->non_negative("centroid_shift_tactels", p.centroid_shift_tactels);
  return p;
}

// The scenario's `object_overrides:` mapping as "key=value" texts (values in YAML flow style).
std::vector<std::string> object_override_texts(const std::optional<io::ConfigMap>& m) {
  std::vector<std::string> out;
  if (!m) return out;
  for (const auto& [key, value] : m->entries()) {
    if (!value.node().IsScalar() && !value.node().IsSequence())
      value.fail("must be a number, a string or a [x, y, z] list");
    YAML::Emitter emitter;
    emitter << YAML::Flow << value.node();
    out.push_back(key + "=" + emitter.c_str());
  }
  return out;
}

std::filesystem::path data_root() {
  if (const char* env = std::getenv("FINGERBENCH_DATA_DIR"); env != nullptr && *env != '\0')
    return env;
  return FINGERBENCH_SOURCE_DIR;
}

}  // namespace

std::filesystem::path scenario_directory() { return data_root() / "scenarios"; }

std::vector<std::string> scenario_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(scenario_directory(), ec)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

const char* to_string(Presentation p) {
  switch (p) {
    case Presentation::Side:
      return "side";
    case Presentation::SideF3Up:
      return "side-f3-up";
    case Presentation::Top:
      return "top";
  }
  return "?";
}

Eigen::Matrix3d presentation_rotation(Presentation p) {
  Eigen::Matrix3d r;
  switch (p) {
    case Presentation::Side:  // palm x up, palm normal along world +x
      r << 0, 0, 1, 0, -1, 0, 1, 0, 0;
      break;
    case Presentation::SideF3Up:  // palm y up, palm normal along world +x
      r << 0, 0, 1, 1, 0, 0, 0, 1, 0;
      break;
    case Presentation::Top:  // palm normal down
      r << 1, 0, 0, 0, -1, 0, 0, 0, -1;
      break;
  }
  return r;
}

Scenario load_scenario(const std::string& name_or_path, std::span<const std::string> overrides) {
  std::filesystem::path path = name_or_path;
  if (path.extension() != ".yaml") {
    path = scenario_directory() / (name_or_path + ".yaml");
    if (!std::filesystem::exists(path)) {
      std::string known;
      for (const std::string& n : scenario_names()) known += (known.empty() ? "" : ", ") + n;
      throw io::ConfigError("unknown scenario '" + name_or_path + "': no " + path.string() +
                            " (known: " + known +
                            "; FINGERBENCH_DATA_DIR=DIR reads DIR/scenarios instead)");
    }
  }
  // Split the overrides: object ones go to the object loader (which drops the "object." of the
  // key, keeping it in messages), the rest to the scenario document.
  std::vector<std::string> object_sets;
  std::vector<std::string> scenario_sets;
  for (const std::string& o : overrides) {
    if (starts_with(o, "object."))
      object_sets.push_back(o);
    else
      scenario_sets.push_back(o);
  }
  io::ConfigDocument doc = io::ConfigDocument::load_file(path);
  for (const std::string& o : scenario_sets) doc.apply_override(o);
  const io::ConfigMap root = doc.root();

  Scenario s;
  s.source = path.string();
  s.effective_yaml = doc.emit();
  s.name = root.string("name", path.stem().string());
  s.description = root.string("description", "");
  s.object_overrides = object_override_texts(root.optional_mapping("object_overrides"));
  object_sets.insert(object_sets.begin(), s.object_overrides.begin(), s.object_overrides.end());
  {
    const io::ConfigValue object_name = root.get("object");
    try {
      s.object = objects::load_object(object_name.as_string(), object_sets);
    } catch (const io::ConfigError& e) {
      // Unknown object names point at the scenario line that asked for it.
      if (object_sets.empty() && std::string(e.what()).find("unknown object") != std::string::npos)
        object_name.fail(e.what());
      throw;
    }
  }
  s.policy = root.string("policy", "paper");
  {
    std::vector<std::string_view> known;
    for (const core::PolicyInfo& p : core::policy_catalogue()) known.push_back(p.name);
    if (std::find(known.begin(), known.end(), s.policy) == known.end()) {
      std::string list;
      for (std::string_view n : known) list += (list.empty() ? "" : ", ") + std::string(n);
      root.get("policy").fail("unknown policy '" + s.policy + "' (known: " + list + ")");
    }
  }
  s.thresholds = read_scenario_thresholds(root.mapping("thresholds"));
  // `none` keeps the scenario's own, so a sweep axis can compare them with learned files.
  if (root.has("thresholds_file") && root.get("thresholds_file").as_string() != "none") {
    // A threshold source for sweeps: a learned file replaces the scenario's own values. Relative
    // paths are taken from the working directory, else from the source tree (thresholds/...).
    const io::ConfigValue file = root.get("thresholds_file");
    std::filesystem::path file_path = file.as_string();
    if (file_path.is_relative() && !std::filesystem::exists(file_path))
      file_path = data_root() / file_path;
    if (!std::filesystem::is_regular_file(file_path))
      file.fail("no thresholds file '" + file.as_string() +
                "' (looked in the working directory and in " + data_root().string() + ")");
    s.thresholds = io::read_thresholds_file(file_path);
    s.thresholds_file = file_path.string();
  }
  s.policy_params = read_policy_params(root.optional_mapping("policy_params"));

  if (const auto hand = root.optional_mapping("hand")) {
    s.hand.layout = hand->enumeration<LayoutChoice>(
        "tactile_layout", {{"pps", LayoutChoice::Pps}, {"bh8-280", LayoutChoice::Bh8280}},
        LayoutChoice::Pps);
    s.hand.presentation = hand->enumeration<Presentation>("presentation",
                                                          {{"side", Presentation::Side},
                                                           {"side-f3-up", Presentation::SideF3Up},
                                                           {"top", Presentation::Top}},
                                                          Presentation::Side);
    if (hand->has("spread_deg"))
      s.hand.spread_rad = hand->number("spread_deg", std::nullopt, {0.0, 180.0}) * kDegToRad;
    s.hand.grasp_torque_nm = hand->positive("grasp_torque_nm", s.hand.grasp_torque_nm);
    s.hand.breakaway_torque_nm = hand->positive("breakaway_torque_nm", s.hand.breakaway_torque_nm);
    s.hand.max_torque_nm = hand->positive("max_torque_nm", s.hand.max_torque_nm);
    s.hand.stiffness_nm_per_rad =
        hand->positive("stiffness_nm_per_rad", s.hand.stiffness_nm_per_rad);
    s.hand.torque_units_per_nm =
        hand->non_negative("torque_units_per_nm", s.hand.torque_units_per_nm);
    s.hand.worm_holding_torque_nm =
        hand->non_negative("worm_holding_torque_nm", s.hand.worm_holding_torque_nm);
    s.hand.integral_time_s = hand->non_negative("integral_time_s", s.hand.integral_time_s);
    if (s.hand.grasp_torque_nm > s.hand.max_torque_nm)
      hand->get("grasp_torque_nm").fail("exceeds hand.max_torque_nm");
  }
  if (const auto grasp = root.optional_mapping("grasp")) {
    if (grasp->has("object_in_palm_m"))
      s.grasp.object_in_palm_m = grasp->vector3("object_in_palm_m");
    s.grasp.close_time_s = grasp->positive("close_time_s", s.grasp.close_time_s);
    s.grasp.settle_time_s = grasp->non_negative("settle_time_s", s.grasp.settle_time_s);
    if (grasp->has("close_overshoot_counts"))
      s.grasp.close_overshoot_counts = grasp->non_negative("close_overshoot_counts", 0.0);
    // Removed with the stiff position hold it configured: the worm drive holds the fingers now.
    if (grasp->has("hold_torque_nm"))
      grasp->get("hold_torque_nm")
          .fail("was removed: the fingers' worm drives hold them (hand.worm_holding_torque_nm)");
  }
  if (const auto lift = root.optional_mapping("lift")) {
    s.lift.height_m = lift->non_negative("height_m", s.lift.height_m);
    s.lift.speed_m_s = lift->positive("speed_m_s", s.lift.speed_m_s);
    s.lift.settle_time_s = lift->non_negative("settle_time_s", s.lift.settle_time_s);
  }
  if (const auto path_map = root.optional_mapping("path")) {
    ObjectPath p;
    p.translation_m = path_map->vector3("translate_m", Eigen::Vector3d::Zero());
    p.rotation_rad = path_map->number("rotate_deg", 0.0, {-180.0, 180.0}) * kDegToRad;
    p.rotation_axis = path_map->vector3("axis", Eigen::Vector3d::UnitZ());
    p.spread_delta_rad = path_map->number("spread_delta_deg", 0.0, {-180.0, 180.0}) * kDegToRad;
    s.executed_steps = static_cast<int>(path_map->integer("steps", 0, 0, 100000));
    p.max_step_m = path_map->positive("plan_step_mm", p.max_step_m * 1e3) * 1e-3;
    p.max_step_rad = path_map->positive("plan_step_deg", p.max_step_rad / kDegToRad) * kDegToRad;
    if (p.rotation_rad != 0.0 && p.rotation_axis.norm() == 0.0)
      path_map->get("axis").fail("must not be zero when rotate_deg is set");
    // Only `steps` (how slowly to execute) keeps the planner's default path for the object.
    const bool motion_given = path_map->has("translate_m") || path_map->has("rotate_deg") ||
                              path_map->has("spread_delta_deg") || path_map->has("axis") ||
                              path_map->has("plan_step_mm") || path_map->has("plan_step_deg");
    if (motion_given) s.path = p;
  }
  if (const auto planner = root.optional_mapping("planner")) {
    s.planner_errors.bias_counts = planner->number("bias_counts", 0.0);
    if (planner->has("finger_bias_counts")) {
      const Eigen::Vector3d b = planner->vector3("finger_bias_counts");
      s.planner_errors.finger_bias_counts = {b.x(), b.y(), b.z()};
    }
    s.planner_errors.noise_counts = planner->non_negative("noise_counts", 0.0);
    s.planner_errors.size_error = planner->number("size_error", 0.0, {-0.5, 0.5});
    s.planner_squeeze_m = planner->non_negative("squeeze_mm", 0.0) * 1e-3;
    static constexpr std::string_view kReferences[] = {"measured", "nominal"};
    s.plan_from_measured_pose = planner->choice("reference", kReferences, 0) == 0;
  }
  if (const auto sensor = root.optional_mapping("sensor")) {
    s.sensor.noise_std_kpa = sensor->non_negative("noise_std_kpa", 0.0);
    s.sensor.drift_kpa_per_sqrt_s = sensor->non_negative("drift_kpa_per_sqrt_s", 0.0);
    s.sensor.dead_fraction = sensor->number("dead_fraction", 0.0, {0.0, 1.0});
  }
  if (const auto tactile = root.optional_mapping("tactile")) {
    CompliantLayer& l = s.tactile_layer;
    l.thickness_m = tactile->positive("layer_thickness_mm", l.thickness_m * 1e3) * 1e-3;
    l.exponent = tactile->number("layer_exponent", l.exponent, {0.1, 4.0});
    l.fallback_sigma_m = tactile->positive("fallback_sigma_mm", l.fallback_sigma_m * 1e3) * 1e-3;
    l.fallback_max_gap_m =
        tactile->non_negative("fallback_max_gap_mm", l.fallback_max_gap_m * 1e3) * 1e-3;
  }
  if (const auto physics = root.optional_mapping("physics")) {
    s.physics.rate_hz = physics->number("rate_hz", s.physics.rate_hz, {60.0, 10000.0});
    s.physics.solver_iterations = static_cast<int>(
        physics->integer("solver_iterations", s.physics.solver_iterations, 1, 1000));
    s.physics.articulated_warmstarting =
        physics->boolean("articulated_warmstarting", s.physics.articulated_warmstarting);
    s.physics.friction_anchors = physics->boolean("friction_anchors", s.physics.friction_anchors);
  }
  if (const auto table = root.optional_mapping("table")) {
    s.table.enabled = table->boolean("enabled", true);
    s.table.friction = table->non_negative("friction", s.table.friction);
    // A small half extent turns the table into a pedestal the fingers can reach past.
    s.table.half_extent_m = table->positive("half_extent_m", s.table.half_extent_m);
    s.table.thickness_m = table->positive("thickness_m", s.table.thickness_m);
  }
  if (const auto task = root.optional_mapping("task")) {
    s.task.tactile_rate_hz = task->number("tactile_rate_hz", 30.0, {1.0, 1000.0});
    s.task.timeout_s = task->positive("timeout_s", s.task.timeout_s);
    s.task.hold_time_s = task->non_negative("hold_time_s", s.task.hold_time_s);
    s.task.drop_distance_m = task->positive("drop_distance_m", s.task.drop_distance_m);
  }
  root.finish();
  return s;
}

}  // namespace fingerbench::sim

namespace fingerbench::sim {
namespace {

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json object_json(const objects::ObjectSpec& o) {
  nlohmann::json j;
  j["name"] = o.name;
  j["source"] = o.source_file;
  j["mass_kg"] = o.mass_kg;
  j["total_mass_kg"] = o.total_mass_kg();
  j["com_m"] = vec3(o.com_m);
  j["inertia_diag_kgm2"] = vec3(o.inertia_diag_kgm2);
  j["friction"] = o.friction;
  j["rolling_friction"] = o.rolling_friction;
  j["spinning_friction"] = o.spinning_friction;
  j["restitution"] = o.restitution;
  j["hollow"] = o.hollow;
  j["primitives"] = o.shapes.size();
  nlohmann::json inner = nlohmann::json::array();
  for (const objects::InnerMass& m : o.inner_masses)
    inner.push_back({{"radius_m", m.radius_m},
                     {"mass_kg", m.mass_kg},
                     {"friction", m.friction},
                     {"rolling_friction", m.rolling_friction},
                     {"restitution", m.restitution},
                     {"start_position_m", vec3(m.start_position_m)}});
  j["inner_masses"] = inner;
  return j;
}

}  // namespace

nlohmann::json scenario_params_json(const Scenario& s) {
  nlohmann::json j;
  j["scenario"] = s.name;
  j["scenario_source"] = s.source;
  j["object"] = object_json(s.object);
  j["object_overrides"] = s.object_overrides;
  j["policy"] = s.policy;
  nlohmann::json th;
  for (std::size_t f = 0; f < 3; ++f) {
    th["F" + std::to_string(f + 1)] = {{"readjust_kpa", s.thresholds.finger[f].readjust_kpa},
                                       {"safety_kpa", s.thresholds.finger[f].safety_kpa},
                                       {"change_kpa", s.thresholds.finger[f].change_kpa}};
  }
  th["max_readjustments"] = s.thresholds.max_readjustments;
  th["torque_increment_nm"] = s.thresholds.torque_increment_nm;
  th["contact_floor_kpa"] = s.thresholds.contact_floor_kpa;
  j["thresholds"] = th;
  if (!s.thresholds_file.empty()) j["thresholds_file"] = s.thresholds_file;
  const core::PolicyParams& p = s.policy_params;
  j["policy_params"] = {{"squeeze_torque_nm", p.squeeze_torque_nm},
                        {"pi_kp_nm_per_kpa", p.pi_kp_nm_per_kpa},
                        {"pi_ki_nm_per_kpa_s", p.pi_ki_nm_per_kpa_s},
                        {"pi_min_torque_nm", p.pi_min_torque_nm},
                        {"pi_max_torque_nm", p.pi_max_torque_nm},
                        {"rebaseline_settle_frames", p.rebaseline_settle_frames},
                        {"rebaseline_max", p.rebaseline_max},
                        {"centroid_shift_tactels", p.centroid_shift_tactels}};
  j["hand"] = {{"tactile_layout", s.hand.layout == LayoutChoice::Pps ? "pps" : "bh8-280"},
               {"presentation", to_string(s.hand.presentation)},
               {"grasp_torque_nm", s.hand.grasp_torque_nm},
               {"breakaway_torque_nm", s.hand.breakaway_torque_nm},
               {"max_torque_nm", s.hand.max_torque_nm},
               {"stiffness_nm_per_rad", s.hand.stiffness_nm_per_rad},
               {"torque_units_per_nm", s.hand.torque_units_per_nm},
               {"worm_holding_torque_nm", s.hand.worm_holding_torque_nm},
               {"integral_time_s", s.hand.integral_time_s}};
  if (s.hand.spread_rad) j["hand"]["spread_rad"] = *s.hand.spread_rad;
  j["grasp"] = {{"close_time_s", s.grasp.close_time_s},
                {"settle_time_s", s.grasp.settle_time_s},
                {"close_overshoot_counts", s.grasp.overshoot_counts(s.hand)}};
  if (s.grasp.object_in_palm_m) j["grasp"]["object_in_palm_m"] = vec3(*s.grasp.object_in_palm_m);
  j["lift"] = {{"height_m", s.lift.height_m},
               {"speed_m_s", s.lift.speed_m_s},
               {"settle_time_s", s.lift.settle_time_s}};
  if (s.path) {
    j["path"] = {{"translate_m", vec3(s.path->translation_m)},
                 {"rotate_rad", s.path->rotation_rad},
                 {"axis", vec3(s.path->rotation_axis)},
                 {"spread_delta_rad", s.path->spread_delta_rad},
                 {"executed_steps", s.executed_steps},
                 {"plan_step_m", s.path->max_step_m},
                 {"plan_step_rad", s.path->max_step_rad}};
  }
  j["planner"] = {{"bias_counts", s.planner_errors.bias_counts},
                  {"finger_bias_counts", s.planner_errors.finger_bias_counts},
                  {"noise_counts", s.planner_errors.noise_counts},
                  {"size_error", s.planner_errors.size_error},
                  {"squeeze_m", s.planner_squeeze_m},
                  {"reference", s.plan_from_measured_pose ? "measured" : "nominal"}};
  j["sensor"] = {{"noise_std_kpa", s.sensor.noise_std_kpa},
                 {"drift_kpa_per_sqrt_s", s.sensor.drift_kpa_per_sqrt_s},
                 {"dead_fraction", s.sensor.dead_fraction},
                 {"min_kpa", s.sensor.range.min_kpa},
                 {"max_kpa", s.sensor.range.max_kpa},
                 {"step_kpa", s.sensor.range.step_kpa}};
  j["tactile"] = {{"layer_thickness_m", s.tactile_layer.thickness_m},
                  {"layer_exponent", s.tactile_layer.exponent},
                  {"fallback_sigma_m", s.tactile_layer.fallback_sigma_m},
                  {"fallback_max_gap_m", s.tactile_layer.fallback_max_gap_m}};
  j["physics"] = {{"rate_hz", s.physics.rate_hz},
                  {"solver_iterations", s.physics.solver_iterations},
                  {"friction_anchors", s.physics.friction_anchors},
                  {"articulated_warmstarting", s.physics.articulated_warmstarting},
                  {"contact_erp", s.physics.contact_erp},
                  {"friction_erp", s.physics.friction_erp},
                  {"split_impulse", false},
                  {"gravity_mps2", vec3(s.physics.gravity_mps2)}};
  j["table"] = {{"enabled", s.table.enabled},
                {"friction", s.table.friction},
                {"half_extent_m", s.table.half_extent_m},
                {"thickness_m", s.table.thickness_m}};
  j["task"] = {{"tactile_rate_hz", s.task.tactile_rate_hz},
               {"timeout_s", s.task.timeout_s},
               {"hold_time_s", s.task.hold_time_s},
               {"drop_distance_m", s.task.drop_distance_m}};
  return j;
}

double GraspSetup::overshoot_counts(const HandSetup& hand) const {
  if (close_overshoot_counts) return *close_overshoot_counts;
  return core::kinematics::proximal_counts(hand.max_torque_nm / hand.stiffness_nm_per_rad);
}

}  // namespace fingerbench::sim
