#pragma once
// What the checks share: running trials in parallel in a deterministic order, a hold-only trial
// that measures the grasp's contacts from Bullet's manifolds, and small formatting helpers.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "fingerbench/sim/scenario.hpp"
#include "fingerbench/sim/trial.hpp"
#include "fingerbench/validate/check.hpp"

namespace fingerbench::validate {

// fn(i) for i in [0, n) on up to `jobs` threads; results in index order, so nothing depends on
// the thread count. The first exception is rethrown after every started call has finished.
template <class T, class Fn>
std::vector<T> parallel_map(int jobs, std::size_t n, Fn fn) {
  std::vector<T> out(n);
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        out[i] = fn(i);
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;
      }
    }
  };
  const auto threads = static_cast<std::size_t>(std::max(1, jobs));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < std::min(threads, n); ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

// The scenario as the check's own overrides make it, without the context's extra ones: what a
// check computes its goal from (the catalogue's object, the check's own settings).
sim::Scenario load_goal_scenario(const std::string& scenario, const Overrides& own);

// A trial request: the check's own overrides, then the context's extra ones.
sim::TrialRequest make_request(const std::string& scenario, const Overrides& own,
                               const CheckContext& context, std::uint64_t seed = 0,
                               bool record_series = false);

// The contacts of the hand (fingers and palm) on the object shell after a step, from Bullet's
// manifolds: summed normal force, and what the contacts can carry against gravity by friction
// and by their normals' upward components: capacity = sum_i Fn_i (mu cos(beta_i) + sin(beta_i)),
// beta_i the elevation of the force the hand applies at contact i (grasp-physics.md section 4).
struct GraspContacts {
  double normal_sum_n = 0.0;
  double capacity_per_mu_n = 0.0;  // sum Fn cos(beta): the part friction multiplies
  double capacity_normal_n = 0.0;  // sum Fn sin(beta): the part the normals carry directly
  double palm_n = 0.0;
  int points = 0;
  double capacity_n(double mu) const { return mu * capacity_per_mu_n + capacity_normal_n; }
};
GraspContacts measure_grasp_contacts(sim::Scene& scene);

// A hold-only trial: close with the scenario's grasp torque (torque-limited fingers), lift, then
// instead of the task hold still for hold_s while measuring.
struct HoldProbe {
  bool lifted = false;   // the object rose with the hand and a finger touches it after the hold
  double slip_mm = 0.0;  // object motion relative to the palm from before the lift to the end
  double hold_slip_mm = 0.0;       // the same over the hold only
  double hold_rotation_deg = 0.0;  // the object's rotation relative to the palm over the hold
  GraspContacts contacts;          // averaged over the last 0.5 s of the hold
  std::array<double, 3> drive_torque_nm{};  // each proximal motor's torque at the end
  std::array<double, 3> torque_limit_nm{};  // each finger's applied limit at the end
  std::array<bool, 3> broken_away{};        // each finger's TorqueSwitch has slipped
  std::array<bool, 3> touching{};           // each finger touches the object at the end
  std::array<double, 3> finger_normal_n{};  // each finger's normal force on the object, N
  double total_mass_kg = 0.0;
  double mu = 0.0;  // the object's friction as the trial ran it (catalogue x overrides)
};
HoldProbe hold_probe(const std::string& scenario, const Overrides& own, const CheckContext& context,
                     double hold_s);

// The friction coefficient Bullet uses between the pads and an object of friction `mu` (its
// product rule with the pads' own coefficient, sim::FingerDriveConfig::link_friction).
double pad_object_mu(double object_friction);

// Each catalogue object's default presentation, as the default sweep (sweeps/default.yaml) and the
// paper scenarios present it: balls on a 20 mm stand from the side (F1/F2 opposite F3), the box
// from above on a pedestal, everything else standing on the table, grasped from the side. The
// overrides select the object too ("object=NAME" first).
Overrides default_presentation(const std::string& object);

// Every object of the catalogue (objects/data), sorted.
std::vector<std::string> catalogue_objects();

std::string fmt(double v, int digits = 3);                          // fixed, NaN as "nan"
std::string key_value(const std::string& k, const std::string& v);  // "k=v" for details

}  // namespace fingerbench::validate
