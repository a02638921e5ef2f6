#include "fingerbench/sim/scene.hpp"

#include <btBulletDynamicsCommon.h>

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fingerbench::sim {

Scene::Scene(const SceneConfig& config) : config_(config) {
  if (!std::isfinite(config_.touch_distance_m) || config_.touch_distance_m < 0.0) {
    throw std::invalid_argument("SceneConfig.touch_distance_m must be a finite number >= 0");
  }
  world_ = std::make_unique<World>(config_.physics);
  if (config_.table.enabled) table_ = std::make_unique<TableBody>(*world_, config_.table);
  object_ = std::make_unique<ObjectBody>(*world_, config_.object, config_.object_pose);
  hand_ = std::make_unique<HandBody>(*world_, config_.hand);
}

Scene::~Scene() {
  hand_.reset();
  object_.reset();
  table_.reset();
}

void Scene::step() {
  hand_->before_step(world_->dt_s());
  world_->step();
  sweep_contacts();
  hand_->after_step(world_->dt_s(), contacts_);
  for (auto& [id, listener] : listeners_) listener();
}

void Scene::step_until(double t_s) {
  // Time is steps * dt; the tolerance absorbs the rounding of t_s itself.
  const double eps = 1e-9 * world_->dt_s();
  while (world_->time_s() < t_s - eps) step();
}

void Scene::sweep_contacts() {
  contacts_ = HandContactForces{};
  const double inv_dt = 1.0 / world_->dt_s();
  std::array<double, core::kFingerCount> tangential_n{};
  std::array<double, core::kFingerCount> capacity_n{};
  btDispatcher* dispatcher = world_->bullet().getDispatcher();
  const btCollisionObject* shell = object_->shell();
  const int manifolds = dispatcher->getNumManifolds();
  for (int i = 0; i < manifolds; ++i) {
    const btPersistentManifold* pm = dispatcher->getManifoldByIndexInternal(i);
    HandLinkId id = hand_->link_of(pm->getBody0());
    const btCollisionObject* other = pm->getBody1();
    if (id.part == HandPart::None) {
      id = hand_->link_of(pm->getBody1());
      other = pm->getBody0();
    }
    if (id.part == HandPart::None || id.part == HandPart::Other) continue;
    const bool with_object = other == shell;
    double normal_n = 0.0;
    double friction_n = 0.0;
    double cone_n = 0.0;
    bool touching = false;
    for (int j = 0; j < pm->getNumContacts(); ++j) {
      const btManifoldPoint& pt = pm->getContactPoint(j);
      normal_n += pt.getAppliedImpulse() * inv_dt;
      friction_n += std::hypot(pt.m_appliedImpulseLateral1, pt.m_appliedImpulseLateral2) * inv_dt;
      cone_n += pt.m_combinedFriction * pt.getAppliedImpulse() * inv_dt;
      touching = touching || pt.getDistance() <= config_.touch_distance_m;
    }
    const std::size_t k = static_cast<std::size_t>(std::max(id.finger - 1, 0));
    if (with_object && (id.part == HandPart::Proximal || id.part == HandPart::Distal)) {
      tangential_n[k] += friction_n;
      capacity_n[k] += cone_n;
    }
    if (id.part == HandPart::Proximal) contacts_.proximal_any_n[k] += normal_n;
    if (!with_object) continue;
    switch (id.part) {
      case HandPart::Palm:
        contacts_.palm_object_n += normal_n;
        break;
      case HandPart::Proximal:
        contacts_.proximal_object_n[k] += normal_n;
        contacts_.finger_touching[k] = contacts_.finger_touching[k] || touching;
        break;
      case HandPart::Distal:
        contacts_.distal_object_n[k] += normal_n;
        contacts_.finger_touching[k] = contacts_.finger_touching[k] || touching;
        break;
      default:
        break;
    }
  }
  for (std::size_t k = 0; k < core::kFingerCount; ++k)
    contacts_.cone_use[k] = capacity_n[k] > 0.0 ? tangential_n[k] / capacity_n[k] : 0.0;
}

std::vector<Eigen::Vector3d> Scene::inner_mass_positions() const {
  std::vector<Eigen::Vector3d> p;
  for (std::size_t i = 0; i < object_->inner_mass_count(); ++i) {
    p.push_back(object_->inner_mass_position(i));
  }
  return p;
}

double Scene::finger_normal_force_n(int finger) const {
  if (finger < 1 || finger > core::kFingerCount) {
    throw std::invalid_argument("Scene::finger_normal_force_n: finger out of range (1..3)");
  }
  const auto k = static_cast<std::size_t>(finger - 1);
  return contacts_.proximal_object_n[k] + contacts_.distal_object_n[k];
}

bool Scene::finger_touching(int finger) const {
  if (finger < 1 || finger > core::kFingerCount) {
    throw std::invalid_argument("Scene::finger_touching: finger out of range (1..3)");
  }
  return contacts_.finger_touching[static_cast<std::size_t>(finger - 1)];
}

bool Scene::any_finger_touching() const {
  return std::any_of(contacts_.finger_touching.begin(), contacts_.finger_touching.end(),
                     [](bool b) { return b; });
}

std::size_t Scene::add_step_listener(StepListener listener) {
  listeners_.emplace_back(next_listener_id_, std::move(listener));
  return next_listener_id_++;
}

void Scene::remove_step_listener(std::size_t id) {
  std::erase_if(listeners_, [id](const auto& p) { return p.first == id; });
}

}  // namespace fingerbench::sim
