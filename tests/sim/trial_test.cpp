// Trials as a whole: the same scenario and seed give a bit-identical summary.json (apart from
// wall_time_s), and invalid scenarios, objects and --set values fail with an error that names the
// key, before anything is simulated or written.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fingerbench/core/waypoints.hpp"
#include "fingerbench/io/config.hpp"
#include "fingerbench/io/thresholds_file.hpp"
#include "fingerbench/sim/scenario.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fb = fingerbench;
using fb::sim::TrialRequest;

namespace {

// A short paper-cylinder: the whole procedure (close, lift, task, hold), a few seconds of task.
TrialRequest short_cylinder(std::uint64_t seed) {
  TrialRequest r;
  r.scenario = "paper-cylinder";
  r.seed = seed;
  r.overrides = {
      {"task.timeout_s", "1.5"}, {"sensor.noise_std_kpa", "0.3"}, {"planner.noise_counts", "20"}};
  return r;
}

nlohmann::json without_wall_time(nlohmann::json j) {
  j.erase("wall_time_s");
  return j;
}

// The message of the ConfigError that loading the scenario with these overrides throws.
std::string load_error(const std::vector<std::string>& overrides,
                       const std::string& scenario = "paper-cylinder") {
  try {
    fb::sim::load_scenario(scenario, overrides);
  } catch (const fb::io::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TrialTest, SameScenarioAndSeedGiveBitIdenticalSummary) {
  const fb::sim::TrialResult a = fb::sim::run_trial(short_cylinder(7));
  const fb::sim::TrialResult b = fb::sim::run_trial(short_cylinder(7));
  const std::string ja = without_wall_time(fb::sim::summary_json(a)).dump();
  const std::string jb = without_wall_time(fb::sim::summary_json(b)).dump();
  EXPECT_EQ(ja, jb);
  // The trial really ran: it simulated past the lift and recorded the parameters in force.
  EXPECT_GT(a.sim_time_s, 3.0);
  EXPECT_EQ(fb::sim::summary_json(a)["params"]["seed"], 7);
}

TEST(TrialTest, AnotherSeedChangesTheNoisyTrial) {
  const auto a = fb::sim::summary_json(fb::sim::run_trial(short_cylinder(1)));
  const auto b = fb::sim::summary_json(fb::sim::run_trial(short_cylinder(2)));
  EXPECT_NE(without_wall_time(a)["metrics"].dump(), without_wall_time(b)["metrics"].dump());
}

TEST(TrialTest, SummaryHasEveryRequiredField) {
  const auto j = fb::sim::summary_json(fb::sim::run_trial(short_cylinder(0)));
  for (const char* key : {"scenario", "object", "policy", "seed", "params", "outcome",
                          "stop_finger", "metrics", "sim_time_s", "wall_time_s"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"goal_error_mm", "slip_mm", "contact_breaks", "readjustments",
                          "min_pressure_kpa", "max_pressure_kpa", "cone_use_at_start"})
    EXPECT_TRUE(j["metrics"].contains(key)) << key;
  EXPECT_EQ(j["metrics"]["readjustments"].size(), 3u);
  for (const char* key : {"physics", "versions", "thresholds", "tactile", "planner", "plan"})
    EXPECT_TRUE(j["params"].contains(key)) << key;
  EXPECT_EQ(j["object"], "tin");
}

// The lifted tin's weight hangs on friction, so as the task starts every finger spends part of
// its friction cone (and none more than all of it: Coulomb's bound).
TEST(TrialTest, TheTasksStartRecordsTheFrictionTheGraspSpends) {
  const fb::sim::TrialResult r = fb::sim::run_trial(short_cylinder(0));
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_GT(r.metrics.cone_use_at_start[f], 0.05) << "F" << f + 1;
    EXPECT_LE(r.metrics.cone_use_at_start[f], 1.0 + 1e-6) << "F" << f + 1;
  }
}

TEST(TrialTest, AnObjectTheHandDoesNotLiftIsDroppedWithoutATask) {
  // Fingers closed with almost no torque leave the tin standing on the table.
  TrialRequest r;
  r.scenario = "paper-cylinder";
  r.overrides = {{"hand.grasp_torque_nm", "0.001"}};
  const fb::sim::TrialResult result = fb::sim::run_trial(r);
  EXPECT_EQ(result.outcome, fb::sim::TrialOutcome::Dropped);
  EXPECT_EQ(result.params["plan"]["waypoints_executed"], 0);
  EXPECT_EQ(result.metrics.readjustments, (std::array<int, 3>{0, 0, 0}));
  EXPECT_NE(result.params["plan"]["truncation"].get<std::string>().find("not lifted"),
            std::string::npos);
}

TEST(TrialTest, TheTaskPlansOnlyWhatItReachesAndRunsAsOnTheWholePlan) {
  TrialRequest lazy_request = short_cylinder(3);
  lazy_request.record_series = true;
  TrialRequest whole_request = lazy_request;
  // The trajectory read to its end before the task starts: the plan as it was made up front.
  whole_request.task_driver = [](fb::sim::TaskPhase& phase) {
    fb::core::all_waypoints(phase.trajectory);
    return fb::sim::run_task_phase_simulated(phase);
  };
  const fb::sim::TrialResult lazy = fb::sim::run_trial(lazy_request);
  const fb::sim::TrialResult whole = fb::sim::run_trial(whole_request);

  nlohmann::json lazy_summary = without_wall_time(fb::sim::summary_json(lazy));
  nlohmann::json whole_summary = without_wall_time(fb::sim::summary_json(whole));
  const nlohmann::json lazy_plan = lazy_summary["params"]["plan"];
  const nlohmann::json whole_plan = whole_summary["params"]["plan"];
  // Only how far the planner looked differs.
  for (nlohmann::json* j : {&lazy_summary, &whole_summary}) {
    for (const char* key : {"planned_through", "trajectory_waypoints", "truncated", "truncation"})
      (*j)["params"]["plan"].erase(key);
  }
  EXPECT_EQ(lazy_summary.dump(), whole_summary.dump());
  ASSERT_EQ(lazy.series.size(), whole.series.size());
  for (std::size_t i = 0; i < lazy.series.size(); ++i) {
    EXPECT_EQ(lazy.series[i].time_s, whole.series[i].time_s) << i;
    EXPECT_EQ(lazy.series[i].target_counts, whole.series[i].target_counts) << i;
    EXPECT_EQ(lazy.series[i].max_pressure_kpa, whole.series[i].max_pressure_kpa) << i;
    EXPECT_EQ(lazy.series[i].object_pose, whole.series[i].object_pose) << i;
  }

  // The whole plan finds the tin's truncation (F3 past its fingertip); the 1.5 s task reaches a
  // few planner steps and plans one past the last it executed, so it finds none.
  EXPECT_TRUE(whole_plan["truncated"].get<bool>());
  const std::string failing_step =
      "at step " + std::to_string(whole_plan["planned_through"].get<int>()) + ",";
  EXPECT_NE(whole_plan["truncation"].get<std::string>().find(failing_step), std::string::npos)
      << whole_plan["truncation"];
  const int executed = lazy_plan["waypoints_executed"].get<int>();
  EXPECT_GT(executed, 0);
  EXPECT_LE(lazy_plan["planned_through"].get<int>(), executed + 1);
  EXPECT_LT(lazy_plan["planned_through"].get<int>(), whole_plan["planned_through"].get<int>());
  EXPECT_FALSE(lazy_plan["truncated"].get<bool>());
  EXPECT_LT(lazy_plan["trajectory_waypoints"].get<int>(),
            whole_plan["trajectory_waypoints"].get<int>());
}

TEST(TrialTest, PresentationsAreRotationsWithThePalmWhereTheirNamesSay) {
  using fb::sim::Presentation;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  for (Presentation p : {Presentation::Side, Presentation::SideF3Up, Presentation::Top}) {
    const Eigen::Matrix3d r = fb::sim::presentation_rotation(p);
    EXPECT_TRUE((r.transpose() * r).isIdentity(1e-15)) << fb::sim::to_string(p);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-15) << fb::sim::to_string(p);
  }
  // Columns: the palm's x, y and normal (z) in the world.
  const Eigen::Matrix3d side = fb::sim::presentation_rotation(Presentation::Side);
  EXPECT_TRUE(side.col(0).isApprox(up));         // palm x up: F1 below F2
  EXPECT_NEAR(side.col(2).dot(up), 0.0, 1e-15);  // palm normal horizontal
  const Eigen::Matrix3d f3_up = fb::sim::presentation_rotation(Presentation::SideF3Up);
  EXPECT_TRUE(f3_up.col(1).isApprox(up));  // palm y up: F3 on top
  EXPECT_NEAR(f3_up.col(2).dot(up), 0.0, 1e-15);
  const Eigen::Matrix3d top = fb::sim::presentation_rotation(Presentation::Top);
  EXPECT_TRUE(top.col(2).isApprox(-up));  // palm normal down
}

TEST(TrialTest, AThresholdsFileReplacesTheScenariosThresholds) {
  const std::vector<std::string> sets = {"thresholds_file=thresholds/tin.yaml"};
  const fb::sim::Scenario s = fb::sim::load_scenario("default", sets);
  const fb::core::Thresholds file = fb::io::read_thresholds_file(
      std::filesystem::path(FINGERBENCH_SOURCE_DIR) / "thresholds" / "tin.yaml");
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(s.thresholds.finger[f].readjust_kpa, file.finger[f].readjust_kpa) << f;
    EXPECT_EQ(s.thresholds.finger[f].safety_kpa, file.finger[f].safety_kpa) << f;
    EXPECT_EQ(s.thresholds.finger[f].change_kpa, file.finger[f].change_kpa) << f;
  }
  EXPECT_NE(s.thresholds.finger[1].readjust_kpa,
            fb::sim::load_scenario("default").thresholds.finger[1].readjust_kpa);
  EXPECT_NE(fb::sim::scenario_params_json(s)["thresholds_file"].get<std::string>().find("tin.yaml"),
            std::string::npos);
  EXPECT_EQ(fb::sim::load_scenario("default", std::vector<std::string>{"thresholds_file=none"})
                .thresholds.finger[1]
                .readjust_kpa,
            fb::sim::load_scenario("default").thresholds.finger[1].readjust_kpa);
  EXPECT_NE(load_error({"thresholds_file=thresholds/no-such.yaml"}).find("thresholds_file"),
            std::string::npos);
}

TEST(TrialTest, InvalidValuesNameTheirKey) {
  EXPECT_NE(load_error({"no_such_key=1"}).find("no_such_key"), std::string::npos);
  EXPECT_NE(load_error({"hand.grasp_torque_nm=nan"}).find("grasp_torque_nm"), std::string::npos);
  EXPECT_NE(load_error({"object.mass=-0.4"}).find("mass"), std::string::npos);
  EXPECT_NE(load_error({"object=no-such-object"}).find("no-such-object"), std::string::npos);
  EXPECT_NE(load_error({"policy=no-such-policy"}).find("no-such-policy"), std::string::npos);
  EXPECT_NE(load_error({"policy=no-such-policy"}).find("policy"), std::string::npos);
  EXPECT_NE(load_error({"planner.reference=psychic"}).find("reference"), std::string::npos);
  EXPECT_NE(load_error({"tactile.layer_thickness_mm=-3"}).find("layer_thickness_mm"),
            std::string::npos);
  EXPECT_NE(load_error({"hand.presentation=upside-down"}).find("presentation"), std::string::npos);
  EXPECT_NE(load_error({"table.thickness_m=0"}).find("thickness_m"), std::string::npos);
  EXPECT_NE(load_error({"planner.finger_bias_counts=[1,2]"}).find("finger_bias_counts"),
            std::string::npos);
  EXPECT_EQ(load_error({}), "");  // the scenario itself is valid
}

TEST(TrialTest, InvalidObjectFileNamesFileAndKey) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "fb_trial_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path scenario = dir / "bad-object.yaml";
  {
    std::FILE* f = std::fopen(scenario.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(
        "name: bad-object\nobject: tin\nobject_overrides:\n  density_typo: 3\n"
        "thresholds:\n  F1: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}\n"
        "  F2: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}\n"
        "  F3: {readjust_kpa: 20, safety_kpa: 10, change_kpa: 25}\n",
        f);
    std::fclose(f);
  }
  const std::string e = load_error({}, scenario.string());
  EXPECT_NE(e.find("density_typo"), std::string::npos) << e;
  std::filesystem::remove_all(dir);
}

#ifdef FINGERBENCH_BINARY_DIR
TEST(TrialTest, CliWritesNothingOnInvalidInput) {
  const std::filesystem::path cli =
      std::filesystem::path(FINGERBENCH_BINARY_DIR) / "bench" / "fingerbench";
  if (!std::filesystem::exists(cli)) GTEST_SKIP() << cli << " not built";
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "fb_trial_cli_out";
  std::filesystem::remove_all(out);
  for (const char* bad : {"object.mass=-1", "no_such_key=1", "policy=nope", "object.mass=nan"}) {
    const std::string cmd = "'" + cli.string() + "' run --scenario paper-cylinder --set '" + bad +
                            "' --out '" + out.string() + "' > /dev/null 2>&1";
    EXPECT_NE(std::system(cmd.c_str()), 0) << bad;
    EXPECT_FALSE(std::filesystem::exists(out)) << bad;
  }
}
#endif
