#pragma once
// Fault injection on the simulated bus: what a scenario asks for (FaultSpec), and the per-frame decisions
// (FaultInjector) that the frame encoder and the bus log carry out.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "sensors/input_frames.hpp"
#include "sensors/random_source.hpp"

namespace mu::sim {

enum class FaultKind : std::uint8_t {
  kDrop,                // the frame is not sent (its counter is still used up, as on a real bus)
  kBadCrc,              // the CRC byte is wrong
  kRepeatedCounter,     // the counter of the previous frame again
  kJumpingCounter,      // the counter moves by counter_delta instead of 1
  kSna,                 // every signal with an SNA code carries it
  kOutOfRange,          // every signal with a free code outside its DBC range carries it
  kDegradedQuality,     // Qf = 2 / QBit = 0
  kTimestampJitter,     // the frame arrives up to jitter_us late
  kBackwardsTimestamp,  // one logged timestamp earlier than the line before it
  kFlood,               // unrelated identifiers at a high rate
};

inline constexpr std::size_t kFaultKindCount = 10;

// The scenario-file and fault-CSV spelling, e.g. "bad_crc".
const char* fault_kind_name(FaultKind kind);
bool fault_kind_from_name(std::string_view name, FaultKind& out);

struct FaultSpec {
  FaultKind kind = FaultKind::kDrop;
  // Active for nominal frame times in [start_us, end_us). kBackwardsTimestamp uses start_us only: the first
  // frame logged at or after it is stamped backwards.
  std::int64_t start_us = 0;
  std::int64_t end_us = 0;
  std::uint32_t message_mask = 0;  // bit index_of(message) per targeted input message; frame faults only
  double probability = 1.0;        // per frame in the window; 1 gives a burst
  std::uint8_t counter_delta = 5;  // kJumpingCounter: 2..3 are accepted as lost frames, 4..14 are not
  std::int64_t jitter_us = 2000;   // kTimestampJitter: largest extra delay
  std::int64_t backwards_step_us = 5000;  // kBackwardsTimestamp: how far before the previous line
  double flood_rate_hz = 2000.0;          // kFlood
  std::uint32_t flood_first_id = 0x100;
  std::uint32_t flood_last_id = 0x1FF;
};

constexpr std::uint32_t message_bit(InputMessage message) { return 1U << index_of(message); }

struct FaultNote {
  FaultKind kind;
  std::int64_t detail;  // kind-specific, see FaultCsvWriter
};

// What happens to one frame.
struct FrameFaults {
  bool drop = false;
  FrameCorruption corruption{};
  std::int64_t extra_delay_us = 0;
  std::vector<FaultNote> notes;  // one per fault applied, for the fault CSV

  void note(FaultKind kind, std::int64_t detail);
};

struct FloodFrame {
  std::int64_t time_us;
  hal::CanFrame frame;
};

class FaultInjector {
 public:
  FaultInjector(std::vector<FaultSpec> plan, std::uint64_t run_seed);

  // The faults of the frame of `message` due at `nominal_us`; frames must be asked for in time order.
  FrameFaults decide(InputMessage message, std::int64_t nominal_us);

  // Appends the flood frames due before `to_us` that were not produced yet to `out` (in time order per
  // flood).
  void flood_frames(std::int64_t to_us, std::vector<FloodFrame>& out);

  // Times at which the next logged frame is stamped backwards, with the step, in time order.
  struct Backwards {
    std::int64_t time_us;
    std::int64_t step_us;
  };
  std::vector<Backwards> backwards_timestamps() const;

 private:
  struct FloodState {
    std::size_t spec;
    std::int64_t next_index;  // frames of this flood already produced
    std::uint32_t next_id;
  };

  void apply(const FaultSpec& spec, FrameFaults& faults);

  std::vector<FaultSpec> plan_;
  std::vector<FloodState> floods_;
  RandomSource decisions_;
  RandomSource flood_payload_;
};

}  // namespace mu::sim
