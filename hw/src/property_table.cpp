#include "fingerbench/hw/property_table.hpp"

#include <string>

namespace fingerbench::hw {

const char* to_string(Prop p) {
  static constexpr std::array<const char*, static_cast<std::size_t>(Prop::Count)> names = {
      "VERS", "ROLE", "SN",    "ID", "ERROR", "STAT", "MODE", "TEMP", "CMD",  "T",
      "MT",   "V",    "MV",    "P",  "DP",    "E",    "OT",   "CT",   "M",    "CTS",
      "PIDX", "HOLD", "TSTOP", "KP", "KD",    "KI",   "IPNM", "JP",   "TACT", "TACTID"};
  const auto i = static_cast<std::size_t>(p);
  return i < names.size() ? names[i] : "?";
}

bool is_32bit(Prop p) {
  switch (p) {
    case Prop::P:
    case Prop::DP:
    case Prop::E:
    case Prop::OT:
    case Prop::CT:
    case Prop::M:
    case Prop::CTS:
    case Prop::JP:
      return true;
    default:
      return false;
  }
}

PropertyTable PropertyTable::discovery() {
  PropertyTable t;
  t.set(Prop::VERS, 0);
  t.set(Prop::ROLE, 1);
  t.set(Prop::SN, 2);
  t.set(Prop::ID, 3);
  t.set(Prop::ERROR, 4);
  t.set(Prop::STAT, 5);
  return t;
}

PropertyTable PropertyTable::for_version(int vers) {
  if (vers < kMinSupportedVersion)
    throw UnsupportedFirmware("puck firmware VERS " + std::to_string(vers) +
                              " is older than 64; its property layout is not supported");
  PropertyTable t = discovery();
  t.version_ = vers;
  // Ids 0..48, 50, 52, 54, 56 are the same for every VERS >= 64 (id 44 aside, below).
  t.set(Prop::MODE, 8);
  t.set(Prop::TEMP, 9);
  t.set(Prop::CMD, 29);
  t.set(Prop::T, 42);
  t.set(Prop::MT, 43);
  t.set(Prop::V, 44);
  t.set(Prop::MV, 45);
  t.set(Prop::P, 48);
  t.set(Prop::DP, 50);
  t.set(Prop::E, 52);
  t.set(Prop::OT, 54);
  t.set(Prop::CT, 56);
  if (vers == 64) {
    // VERS 64: M = 96, no HOLD, TSTOP 75, CTS 66, IPNM 83, KP 76 (KD, KI not in the fact sheet).
    t.set(Prop::M, 96);
    t.set(Prop::TSTOP, 75);
    t.set(Prop::CTS, 66);
    t.set(Prop::IPNM, 83);
    t.set(Prop::KP, 76);
    return t;
  }
  // VERS >= 65: the renumbered layout.
  t.set(Prop::M, 58);
  t.set(Prop::TSTOP, 78);
  t.set(Prop::CTS, 68);
  t.set(Prop::IPNM, 86);
  t.set(Prop::KP, 79);
  t.set(Prop::KD, 80);
  t.set(Prop::KI, 81);
  if (vers >= 114 && vers <= 118) t.set(Prop::V, 106);  // VCMD takes 44 in these versions only
  if (vers >= 125) t.set(Prop::JP, 96);
  // HOLD is 94 in 65..131 and 77 from 132 (fact sheet 6.8; pyHand/RCPRG hard-code 77).
  t.set(Prop::HOLD, vers >= 132 ? 77 : 94);
  if (vers >= 142) t.set(Prop::TACT, 106);
  if (vers >= 145) {
    t.set(Prop::TACTID, 107);
    // PIDX = 70 is only confirmed for the >= 145 table (fact sheet 2.4).
    t.set(Prop::PIDX, 70);
  }
  return t;
}

int PropertyTable::require(Prop p) const {
  const int i = id(p);
  if (i < 0)
    throw std::runtime_error(std::string("property ") + to_string(p) +
                             " does not exist (or its id is unknown) in puck firmware VERS " +
                             std::to_string(version_));
  return i;
}

Prop PropertyTable::find(int id) const {
  for (std::size_t i = 0; i < ids_.size(); ++i)
    if (ids_[i] == id) return static_cast<Prop>(i);
  return Prop::Count;
}

}  // namespace fingerbench::hw
