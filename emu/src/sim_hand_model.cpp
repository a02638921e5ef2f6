#include "fingerbench/emu/sim_hand_model.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "fingerbench/sim/scene.hpp"
#include "fingerbench/sim/sim_hand.hpp"

namespace fingerbench::emu {
namespace {

// Pad i is read through the puck of motor i: F1..F3 tips on the finger pucks, palm on the spread
// puck (BarrettHand maps them the same way).
void check_layout(const core::TactileLayout& layout) {
  const auto pads = layout.pads();
  bool ok = pads.size() == 4;
  for (std::size_t i = 0; ok && i < pads.size(); ++i) {
    ok = pads[i].tactel_count() == hw::kCellsPerPad &&
         (i < 3 ? pads[i].finger == static_cast<int>(i) + 1 : pads[i].site == core::PadSite::Palm);
  }
  if (!ok)
    throw std::invalid_argument(
        "SimHandModel: the simulated hand must use the BH8-280 tactile layout (3 fingertip pads "
        "and a palm pad of 24 cells; scenario key hand.tactile_layout: bh8-280)");
}

}  // namespace

SimHandModel::SimHandModel(sim::Scene& scene, sim::SimHand& hand, const SimHandModelConfig& config)
    : scene_(scene), hand_(hand), config_(config) {
  check_layout(hand.tactile_layout());
  if (config.ipnm <= 0)
    throw std::invalid_argument("SimHandModelConfig.ipnm = " + std::to_string(config.ipnm) +
                                ": must be > 0");
  if (config.max_steps_per_advance < 1)
    throw std::invalid_argument("SimHandModelConfig.max_steps_per_advance must be >= 1");
  targets_ = scene.hand().commanded_counts();
  modes_.fill(0);
}

void SimHandModel::set_time_source(std::function<double()> time_source) {
  time_source_ = std::move(time_source);
}

void SimHandModel::advance() {
  if (!time_source_) return;
  const double t = time_source_();
  for (int n = 0; n < config_.max_steps_per_advance && scene_.time_s() < t; ++n) scene_.step();
  lag_s_ = std::max(0.0, t - scene_.time_s());
}

double SimHandModel::step_due_in_s() const {
  if (!time_source_) return std::numeric_limits<double>::infinity();
  // advance() steps while the physics is behind the source, so a step is due as soon as the
  // source passes the physics' time.
  return scene_.time_s() - time_source_();
}

void SimHandModel::check_motor(int motor) {
  if (motor < 0 || motor > 3)
    throw std::invalid_argument("SimHandModel: motor " + std::to_string(motor) + " is not 0..3");
}

double SimHandModel::mt_to_nm(std::int32_t mt) const {
  return static_cast<double>(mt) * 125.0 / static_cast<double>(config_.ipnm);
}

std::int32_t SimHandModel::position_counts(int motor) {
  check_motor(motor);
  return hand_.positions()[static_cast<std::size_t>(motor)];
}

void SimHandModel::pad_pressures_kpa(int motor, std::span<double, hw::kCellsPerPad> out) {
  check_motor(motor);
  const core::TactelRange r = hand_.tactile_layout().pad_range(static_cast<std::size_t>(motor));
  const std::vector<double>& p = hand_.tactile().pressures_kpa;
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = p[r.begin + k];
}

void SimHandModel::command_position(int motor, std::int32_t counts) {
  check_motor(motor);
  targets_[static_cast<std::size_t>(motor)] = counts;
  hand_.command_positions(targets_);
}

void SimHandModel::set_torque_limit_mt(int motor, std::int32_t mt) {
  check_motor(motor);
  // A puck the host has put from PID into IDLE drives nothing: its MT matters only if the host
  // enters PID again (make_safe lowers MT after idling; the worm drive keeps the squeeze).
  const auto i = static_cast<std::size_t>(motor);
  if (idled_[i]) return;
  // The spread's torque is not a grasp parameter in the simulator (fixed spread drive torque).
  if (motor == 3) return;
  hand_.set_torque_limit(motor + 1, mt_to_nm(mt < 0 ? 0 : mt));
}

void SimHandModel::set_mode(int motor, int mode) {
  check_motor(motor);
  // IDLE: the worm drive holds the fingers where they are, the squeeze included; PID: holds the
  // present targets. Both keep the simulated drive's targets and limits as they are.
  const auto i = static_cast<std::size_t>(motor);
  idled_[i] = mode == hw::mode::kIdle && (modes_[i] != hw::mode::kIdle || idled_[i]);
  modes_[i] = mode;
}

void SimHandModel::home(int motor) {
  check_motor(motor);
  ++homes_;
}

}  // namespace fingerbench::emu
