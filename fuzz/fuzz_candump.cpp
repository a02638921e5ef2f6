// libFuzzer target: the candump log parser, the host marks' parser and the log decoder on
// arbitrary text. All may throw CandumpError (that is the expected answer to garbage) but must
// never crash; a line that parses must format and parse back to the same record.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "fingerbench/hw/can_log_replay.hpp"
#include "fingerbench/hw/candump.hpp"
#include "fingerbench/hw/host_marks.hpp"

using namespace fingerbench::hw;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const CandumpLog log = parse_candump_log(text, "fuzz");
    for (const HostMark& m : log.marks) (void)parse_mark(m, "fuzz");
    const auto& records = log.records;
    for (const CandumpRecord& r : records) {
      if (r.rtr || r.nsec % 1000 != 0) continue;  // formatting prints microseconds
      const CandumpRecord back = parse_candump_line(format_candump(r), "fuzz", 1);
      if (!(back.frame == r.frame) || back.raw_id != r.raw_id || back.sec != r.sec ||
          back.nsec != r.nsec || back.iface != r.iface)
        std::abort();
    }
    (void)decode_can_log(records, "fuzz");
  } catch (const CandumpError&) {
  }
  return 0;
}
