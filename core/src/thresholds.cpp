#include "fingerbench/core/thresholds.hpp"

#include <cmath>
#include <sstream>

namespace fingerbench::core {
namespace {

// Messages are built with a stream: GCC 12 reports a false -Wrestrict on chained std::string +.
class Message {
 public:
  template <typename T>
  Message& operator<<(const T& v) {
    out_ << v;
    return *this;
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

std::string check_value(const char* finger, const char* name, double v) {
  if (!std::isfinite(v))
    return (Message() << finger << name << " = " << v << " is not a finite number").str();
  if (v < 0.0)
    return (Message() << finger << name << " = " << v << " is negative (must be >= 0)").str();
  return {};
}

}  // namespace

std::string threshold_error(const Thresholds& t) {
  static constexpr const char* kFingerNames[kFingerCount] = {"F1 ", "F2 ", "F3 "};
  for (int f = 0; f < kFingerCount; ++f) {
    const FingerThresholds& ft = t.finger[static_cast<std::size_t>(f)];
    const char* finger = kFingerNames[f];
    for (const auto& [name, v] : {std::pair<const char*, double>{"readjust_kpa", ft.readjust_kpa},
                                  {"safety_kpa", ft.safety_kpa},
                                  {"change_kpa", ft.change_kpa}}) {
      if (std::string e = check_value(finger, name, v); !e.empty()) return e;
    }
    if (ft.safety_kpa > ft.readjust_kpa)
      return (Message() << finger << "safety_kpa = " << ft.safety_kpa << " exceeds readjust_kpa = "
                        << ft.readjust_kpa << " (safety must be <= readjustment)")
          .str();
    if (ft.change_kpa <= 0.0)
      return (Message() << finger << "change_kpa = " << ft.change_kpa
                        << " must be > 0 (a zero change threshold stops on any noise)")
          .str();
    if (t.contact_floor_kpa >= ft.safety_kpa && ft.safety_kpa > 0.0)
      return (Message() << "contact_floor_kpa = " << t.contact_floor_kpa << " is not below "
                        << finger << "safety_kpa = " << ft.safety_kpa
                        << " (a weak contact would be taken for no contact)")
          .str();
  }
  if (t.max_readjustments < 0)
    return (Message() << "max_readjustments = " << t.max_readjustments << " is negative").str();
  if (std::string e = check_value("", "torque_increment_nm", t.torque_increment_nm); !e.empty())
    return e;
  if (std::string e = check_value("", "contact_floor_kpa", t.contact_floor_kpa); !e.empty())
    return e;
  return {};
}

void validate(const Thresholds& t) {
  if (std::string e = threshold_error(t); !e.empty()) throw InvalidThresholds(e);
}

}  // namespace fingerbench::core
