#include "sensors/fault_plan.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace mu::sim {

namespace {

constexpr std::array<const char*, kFaultKindCount> kFaultKindNames = {
    "drop",         "bad_crc",          "repeated_counter", "jumping_counter",     "sna",
    "out_of_range", "degraded_quality", "timestamp_jitter", "backwards_timestamp", "flood",
};

constexpr std::size_t kFloodPayloadBytes = 8;

bool is_frame_fault(FaultKind kind) {
  return kind != FaultKind::kBackwardsTimestamp && kind != FaultKind::kFlood;
}

bool applies_to(const FaultSpec& spec, InputMessage message, std::int64_t nominal_us) {
  return is_frame_fault(spec.kind) && (spec.message_mask & message_bit(message)) != 0U &&
         nominal_us >= spec.start_us && nominal_us < spec.end_us;
}

std::int64_t flood_time_us(const FaultSpec& spec, std::int64_t index) {
  return spec.start_us +
         static_cast<std::int64_t>(std::llround(static_cast<double>(index) * 1.0e6 / spec.flood_rate_hz));
}

}  // namespace

const char* fault_kind_name(FaultKind kind) { return kFaultKindNames[static_cast<std::size_t>(kind)]; }

bool fault_kind_from_name(std::string_view name, FaultKind& out) {
  for (std::size_t i = 0; i < kFaultKindCount; ++i) {
    if (name == kFaultKindNames[i]) {
      out = static_cast<FaultKind>(i);
      return true;
    }
  }
  return false;
}

void FrameFaults::note(FaultKind kind, std::int64_t detail) { notes.push_back(FaultNote{kind, detail}); }

FaultInjector::FaultInjector(std::vector<FaultSpec> plan, std::uint64_t run_seed)
    : plan_(std::move(plan)),
      decisions_(run_seed, RandomStream::kFaultDecisions),
      flood_payload_(run_seed, RandomStream::kFloodPayload) {
  for (std::size_t i = 0; i < plan_.size(); ++i) {
    if (plan_[i].kind == FaultKind::kFlood) {
      floods_.push_back(FloodState{i, 0, plan_[i].flood_first_id});
    }
  }
}

FrameFaults FaultInjector::decide(InputMessage message, std::int64_t nominal_us) {
  FrameFaults faults{};
  for (const FaultSpec& spec : plan_) {
    if (applies_to(spec, message, nominal_us) && decisions_.chance(spec.probability)) {
      apply(spec, faults);
    }
  }
  return faults;
}

void FaultInjector::apply(const FaultSpec& spec, FrameFaults& faults) {
  FrameCorruption& corruption = faults.corruption;
  std::int64_t detail = 0;
  switch (spec.kind) {
    case FaultKind::kDrop:
      faults.drop = true;
      break;
    case FaultKind::kBadCrc:
      corruption.crc_xor = static_cast<std::uint8_t>(1U + decisions_.below(255U));
      detail = corruption.crc_xor;
      break;
    case FaultKind::kRepeatedCounter:
      corruption.counter = CounterMode::kRepeatLast;
      break;
    case FaultKind::kJumpingCounter:
      corruption.counter = CounterMode::kJump;
      corruption.counter_delta = spec.counter_delta;
      detail = spec.counter_delta;
      break;
    case FaultKind::kSna:
      corruption.signals_sna = true;
      break;
    case FaultKind::kOutOfRange:
      corruption.signals_out_of_range = true;
      break;
    case FaultKind::kDegradedQuality:
      corruption.quality_degraded = true;
      break;
    case FaultKind::kTimestampJitter:
      faults.extra_delay_us =
          static_cast<std::int64_t>(decisions_.below(static_cast<std::uint64_t>(spec.jitter_us) + 1U));
      detail = faults.extra_delay_us;
      break;
    case FaultKind::kBackwardsTimestamp:
    case FaultKind::kFlood:
      return;
  }
  faults.note(spec.kind, detail);
}

void FaultInjector::flood_frames(std::int64_t to_us, std::vector<FloodFrame>& out) {
  for (FloodState& flood : floods_) {
    const FaultSpec& spec = plan_[flood.spec];
    for (std::int64_t time_us = flood_time_us(spec, flood.next_index);
         time_us < to_us && time_us < spec.end_us; time_us = flood_time_us(spec, ++flood.next_index)) {
      FloodFrame entry{time_us, hal::CanFrame{}};
      entry.frame.id = flood.next_id;
      entry.frame.len = static_cast<std::uint8_t>(kFloodPayloadBytes);
      const std::uint64_t bits = flood_payload_.next_u64();
      for (std::size_t i = 0; i < kFloodPayloadBytes; ++i) {
        entry.frame.data[i] = static_cast<std::uint8_t>(bits >> (8U * i));
      }
      out.push_back(entry);
      flood.next_id = flood.next_id >= spec.flood_last_id ? spec.flood_first_id : flood.next_id + 1U;
    }
  }
}

std::vector<FaultInjector::Backwards> FaultInjector::backwards_timestamps() const {
  std::vector<Backwards> result;
  for (const FaultSpec& spec : plan_) {
    if (spec.kind == FaultKind::kBackwardsTimestamp) {
      result.push_back(Backwards{spec.start_us, spec.backwards_step_us});
    }
  }
  std::sort(result.begin(), result.end(),
            [](const Backwards& a, const Backwards& b) { return a.time_us < b.time_us; });
  return result;
}

}  // namespace mu::sim
