#pragma once
// Puck property ids by firmware version (fact sheet sections 2.4 and 2.6, from libbarrett's
// property_list.cpp). Only the properties this driver uses are listed; an id of -1 means the
// firmware lacks the property or the fact sheet does not give its id for that version (we then
// refuse to use it rather than guess).
#include <array>
#include <cstdint>
#include <stdexcept>

namespace fingerbench::hw {

enum class Prop : std::uint8_t {
  VERS,
  ROLE,
  SN,
  ID,
  ERROR,
  STAT,
  MODE,
  TEMP,
  CMD,
  T,
  MT,
  V,
  MV,
  P,
  DP,
  E,
  OT,
  CT,
  M,
  CTS,
  PIDX,
  HOLD,
  TSTOP,
  KP,
  KD,
  KI,
  IPNM,
  JP,
  TACT,
  TACTID,
  Count
};
const char* to_string(Prop p);
// True for properties that occupy two ids (value is 32-bit): P, DP, E, OT, CT, M, CTS, JP.
bool is_32bit(Prop p);

inline constexpr int kMinSupportedVersion = 64;  // VERS <= 63 uses older layouts we do not know

class UnsupportedFirmware : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class PropertyTable {
 public:
  // The table for a motor puck running main firmware version `vers`. Throws UnsupportedFirmware
  // for vers < 64.
  static PropertyTable for_version(int vers);
  // Monitor firmware (STAT = 0) and pucks of unknown type: ids 0..7 only (VERS, ROLE, SN, ID,
  // ERROR, STAT); safe for discovery.
  static PropertyTable discovery();

  int version() const { return version_; }
  // -1 when absent.
  int id(Prop p) const { return ids_[static_cast<std::size_t>(p)]; }
  bool has(Prop p) const { return id(p) >= 0; }
  // Like id() but throws std::runtime_error naming the property and version when absent.
  int require(Prop p) const;
  // The property with this id, or Prop::Count when none of ours.
  Prop find(int id) const;

 private:
  PropertyTable() { ids_.fill(-1); }
  void set(Prop p, int id) { ids_[static_cast<std::size_t>(p)] = static_cast<std::int16_t>(id); }

  int version_ = -1;
  std::array<std::int16_t, static_cast<std::size_t>(Prop::Count)> ids_{};
};

// Values of MODE (8), STAT (5), CMD (29), TACT (106) and ROLE bits (fact sheet section 2.5/3).
namespace mode {
inline constexpr int kIdle = 0, kDuty = 1, kTorque = 2, kPid = 3, kVelocity = 4, kTrapezoidal = 5;
}
namespace stat {
inline constexpr int kReset = 0, kError = 1, kReady = 2;
}
namespace cmd {
inline constexpr int kHi = 13, kClose = 18, kMove = 19, kOpen = 20, kTerminate = 21;
}
namespace tact {
inline constexpr int kNone = 0, kTop10 = 1, kFull = 2, kTare = 3;
}
namespace role {
inline constexpr int kProductMask = 0x1F;
inline constexpr int kBHand = 5;
inline constexpr int kStrain = 0x0800;
inline constexpr int kTactile = 0x1000;
}  // namespace role

}  // namespace fingerbench::hw
