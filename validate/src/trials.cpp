#include "trials.hpp"

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include "fingerbench/objects/catalogue.hpp"
#include "fingerbench/sim/hand_config.hpp"
#include "fingerbench/sim/scenario.hpp"
#include "fingerbench/sim/scene.hpp"
#include "fingerbench/sim/sim_hand.hpp"

namespace fingerbench::validate {

sim::Scenario load_goal_scenario(const std::string& scenario, const Overrides& own) {
  std::vector<std::string> texts;
  texts.reserve(own.size());
  for (const auto& [k, v] : own) texts.push_back(k + "=" + v);
  return sim::load_scenario(scenario, texts);
}

sim::TrialRequest make_request(const std::string& scenario, const Overrides& own,
                               const CheckContext& context, std::uint64_t seed,
                               bool record_series) {
  sim::TrialRequest r;
  r.scenario = scenario;
  r.overrides = own;
  r.overrides.insert(r.overrides.end(), context.extra.begin(), context.extra.end());
  r.seed = seed;
  r.record_series = record_series;
  return r;
}

GraspContacts measure_grasp_contacts(sim::Scene& scene) {
  GraspContacts c;
  const Eigen::Vector3d gravity = scene.world().config().gravity_mps2;
  const Eigen::Vector3d up =
      gravity.norm() > 0.0 ? Eigen::Vector3d(-gravity.normalized()) : Eigen::Vector3d::UnitZ();
  const double inv_dt = 1.0 / scene.dt_s();
  const btCollisionObject* shell = scene.object().shell();
  btDispatcher* d = scene.world().bullet().getDispatcher();
  for (int i = 0; i < d->getNumManifolds(); ++i) {
    const btPersistentManifold* pm = d->getManifoldByIndexInternal(i);
    sim::HandLinkId id = scene.hand().link_of(pm->getBody0());
    bool hand_is_a = true;
    const btCollisionObject* other = pm->getBody1();
    if (id.part == sim::HandPart::None) {
      id = scene.hand().link_of(pm->getBody1());
      other = pm->getBody0();
      hand_is_a = false;
    }
    if (id.part == sim::HandPart::None || id.part == sim::HandPart::Other || other != shell)
      continue;
    for (int j = 0; j < pm->getNumContacts(); ++j) {
      const btManifoldPoint& pt = pm->getContactPoint(j);
      const double fn = pt.getAppliedImpulse() * inv_dt;
      if (fn <= 0.0) continue;
      // m_normalWorldOnB points from B towards A: the normal force on A is +n. The force the
      // hand applies to the object is the one on the object's side.
      const btVector3& n = pt.m_normalWorldOnB;
      Eigen::Vector3d on_object(n.x(), n.y(), n.z());
      if (hand_is_a) on_object = -on_object;
      const double sin_beta = std::clamp(on_object.dot(up), -1.0, 1.0);
      const double cos_beta = std::sqrt(std::max(0.0, 1.0 - sin_beta * sin_beta));
      c.normal_sum_n += fn;
      c.capacity_per_mu_n += fn * cos_beta;
      c.capacity_normal_n += fn * sin_beta;
      if (id.part == sim::HandPart::Palm) c.palm_n += fn;
      ++c.points;
    }
  }
  return c;
}

double pad_object_mu(double object_friction) {
  return object_friction * sim::FingerDriveConfig{}.link_friction;
}

HoldProbe hold_probe(const std::string& scenario, const Overrides& own, const CheckContext& context,
                     double hold_s) {
  HoldProbe probe;
  {
    // The goal side: what the catalogue and the check's own settings say, without `extra`.
    const sim::Scenario s = load_goal_scenario(scenario, own);
    probe.total_mass_kg = s.object.total_mass_kg();
    probe.mu = pad_object_mu(s.object.friction);
  }
  sim::TrialRequest request = make_request(scenario, own, context);
  request.task_driver = [&probe, hold_s](sim::TaskPhase& phase) {
    sim::Scene& scene = phase.scene;
    const double lift_dz = scene.hand().wrist_offset_m().z();
    // From where the lift started: an object the closing fingers shifted on the table has not
    // slipped (the can at 2.4 N*m sat 0.85 mm higher once squeezed, before any lift).
    const double start_z = phase.object_z_before_lift_m;
    const auto object_in_palm = [&scene] {
      return Eigen::Isometry3d(scene.hand().palm_pose().inverse() * scene.object_pose());
    };
    const Eigen::Isometry3d before = object_in_palm();
    const double t0 = scene.time_s();
    const double t_avg = t0 + std::max(0.0, hold_s - 0.5);
    scene.step_until(t_avg);
    GraspContacts sum;
    int samples = 0;
    while (scene.time_s() < t0 + hold_s - 1e-9) {
      scene.step();
      const GraspContacts c = measure_grasp_contacts(scene);
      sum.normal_sum_n += c.normal_sum_n;
      sum.capacity_per_mu_n += c.capacity_per_mu_n;
      sum.capacity_normal_n += c.capacity_normal_n;
      sum.palm_n += c.palm_n;
      sum.points += c.points;
      ++samples;
    }
    if (samples > 0) {
      const double k = 1.0 / samples;
      sum.normal_sum_n *= k;
      sum.capacity_per_mu_n *= k;
      sum.capacity_normal_n *= k;
      sum.palm_n *= k;
      sum.points = static_cast<int>(std::lround(sum.points * k));
    }
    probe.contacts = sum;
    const double rise = scene.object_pose().translation().z() - start_z;
    const double palm_rise = scene.hand().wrist_offset_m().z();
    probe.slip_mm = 1e3 * std::abs(palm_rise - rise);
    const Eigen::Isometry3d after = object_in_palm();
    probe.hold_slip_mm = 1e3 * (after.translation() - before.translation()).norm();
    probe.hold_rotation_deg =
        Eigen::AngleAxisd(before.linear().transpose() * after.linear()).angle() * 180.0 /
        std::numbers::pi;
    probe.lifted = lift_dz > 0.0 && rise > 0.5 * lift_dz && scene.any_finger_touching();
    for (int f = 1; f <= 3; ++f) {
      const auto i = static_cast<std::size_t>(f - 1);
      probe.drive_torque_nm[i] = std::abs(scene.hand().proximal_drive_torque_nm(f));
      probe.torque_limit_nm[i] = scene.hand().applied_torque_limit(f);
      probe.touching[i] = scene.finger_touching(f);
      probe.broken_away[i] = scene.hand().broken_away(f);
      probe.finger_normal_n[i] = scene.finger_normal_force_n(f);
    }
    sim::TaskPhaseResult result;
    result.outcome.end = core::TaskEnd::Completed;
    return result;
  };
  (void)sim::run_trial(request);
  return probe;
}

Overrides default_presentation(const std::string& object) {
  const bool ball = object == "plastic-ball" || object == "tennis-ball";
  const bool box = object == "box-lead-ball";
  Overrides o{
      {"object", object}, {"hand.spread_deg", "0"}, {"hand.presentation", box ? "top" : "side"}};
  // Balls and the box stand on a 20 mm pedestal (a stand for a ball, which does not stand on a
  // flat table). For the box, closing from above, the fingertips pass under it within 20 mm of
  // its axis: a 40 mm pedestal stopped them at ~106,500 counts before any touched the box (the
  // box was caught only during the lift, by F1 and F3, 15 mm down).
  if (ball || box)
    o.insert(o.end(), {{"table.half_extent_m", "0.01"}, {"table.thickness_m", "0.2"}});
  return o;
}

std::vector<std::string> catalogue_objects() { return objects::object_names(); }

std::string fmt(double v, int digits) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string key_value(const std::string& k, const std::string& v) { return k + "=" + v; }

}  // namespace fingerbench::validate
