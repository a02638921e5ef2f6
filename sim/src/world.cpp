#include "fingerbench/sim/world.hpp"

#include <btBulletDynamicsCommon.h>

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace fingerbench::sim {

// precision_guard.cpp: referencing it pulls the guard's object file into every link.
using SetDamping = void (btRigidBody::*)(btScalar, btScalar);
SetDamping bullet_precision_guard();

namespace {

[[noreturn]] void invalid(const char* field, double value, const char* why) {
  std::ostringstream s;
  s << field << " = " << value << ": " << why;
  throw std::invalid_argument(s.str());
}

void check_range(const char* field, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream why;
    why << "must be a finite number in [" << lo << ", " << hi << "]";
    invalid(field, value, why.str().c_str());
  }
}

}  // namespace

void validate(const PhysicsConfig& c) {
  check_range("PhysicsConfig.rate_hz", c.rate_hz, 60.0, 20000.0);
  check_range("PhysicsConfig.solver_iterations", c.solver_iterations, 1.0, 1000.0);
  check_range("PhysicsConfig.contact_erp", c.contact_erp, 0.0, 1.0);
  check_range("PhysicsConfig.friction_erp", c.friction_erp, 0.0, 1.0);
  for (int i = 0; i < 3; ++i)
    check_range("PhysicsConfig.gravity_mps2", c.gravity_mps2[i], -100, 100);
}

void validate(const TableConfig& c) {
  check_range("TableConfig.top_z_m", c.top_z_m, -10.0, 10.0);
  check_range("TableConfig.half_extent_m", c.half_extent_m, 0.01, 10.0);
  check_range("TableConfig.thickness_m", c.thickness_m, 0.005, 1.0);
  check_range("TableConfig.friction", c.friction, 0.0, 10.0);
}

World::World(const PhysicsConfig& config) : config_(config), dt_s_(0.0) {
  validate(config_);
  if (bullet_precision_guard() == nullptr) throw std::logic_error("Bullet precision guard missing");
  dt_s_ = config_.dt_s();
  collision_config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                      solver_.get(), collision_config_.get());
  const Eigen::Vector3d& g = config_.gravity_mps2;
  world_->setGravity(btVector3(g.x(), g.y(), g.z()));
  btContactSolverInfo& si = world_->getSolverInfo();
  si.m_numIterations = config_.solver_iterations;
  // Split impulse routes deep joint-limit corrections to a channel the multibody solver ignores
  // (the distal stuck 0.1 rad past its limit in the notes); multibody contacts never use it.
  si.m_splitImpulse = false;
  si.m_erp2 = config_.contact_erp;
  si.m_frictionERP = config_.friction_erp;
  // As PyBullet: no batching of constraint islands, which made multibody grasps slip.
  si.m_minimumSolverBatchSize = 0;
  if (config_.articulated_warmstarting) si.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
}

World::~World() = default;

void World::step() {
  const auto t0 = std::chrono::steady_clock::now();
  // maxSubSteps = 0: exactly one internal step of dt, no interpolation.
  world_->stepSimulation(dt_s_, 0, dt_s_);
  const auto t1 = std::chrono::steady_clock::now();
  stepping_wall_s_ += std::chrono::duration<double>(t1 - t0).count();
  ++steps_;
}

}  // namespace fingerbench::sim
