#pragma once
// Basic quantities shared by every module: finger and motor indexing, motor counts.
#include <array>
#include <cstdint>

namespace fingerbench::core {

inline constexpr int kFingerCount = 3;  // F1, F2, F3
inline constexpr int kMotorCount = 4;   // F1, F2, F3, spread

// Motor order everywhere (CSV columns, CAN pucks 11..14, arrays): F1, F2, F3, SPREAD.
enum class Motor : std::uint8_t { F1 = 0, F2 = 1, F3 = 2, Spread = 3 };

// Encoder counts of the four motors, in Motor order.
using MotorCounts = std::array<std::int32_t, kMotorCount>;

// One value per finger, index 0 = F1. Fingers are numbered 1..3 in events and outcomes.
using FingerValues = std::array<double, kFingerCount>;

}  // namespace fingerbench::core
