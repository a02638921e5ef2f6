#include "fingerbench/hw/bus_load.hpp"

namespace fingerbench::hw {

CycleTraffic planned_cycle_traffic(int pads, bool secondary_encoder, int mt_sets) {
  CycleTraffic t;
  t.add(1, true);  // GET P -> group 5
  for (int m = 0; m < 4; ++m) t.add(secondary_encoder ? 6 : 3, false);
  if (pads > 0) {
    t.add(1, true);  // GET TACT -> group 5
    for (int i = 0; i < 5 * pads; ++i) t.add(8, false);
  }
  for (int m = 0; m < 4; ++m) t.add(6, true);        // SET P, 32-bit
  for (int i = 0; i < mt_sets; ++i) t.add(6, true);  // SET MT
  return t;
}

}  // namespace fingerbench::hw
