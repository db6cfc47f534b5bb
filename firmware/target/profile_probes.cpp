#include "target/profile_probes.hpp"

#include <array>
#include <cstddef>

#include "board/cycle_timer.hpp"
#include "estimator/profile.hpp"
#include "target/console.hpp"

namespace mu::target {
namespace {

using est::profile::Section;

constexpr auto kSections = static_cast<std::size_t>(Section::kCount);
constexpr std::uint64_t kInstructionsPerCount = 40;  // 25 MHz timer, 1 ns per instruction

struct SectionTotals {
  std::array<std::uint32_t, kSections> started_at{};
  std::array<std::uint64_t, kSections> counts{};
  std::array<std::uint32_t, kSections> calls{};
};
SectionTotals g_totals;

}  // namespace

void print_profile(std::uint32_t steps) {
  if (steps == 0U) {
    ConsoleLine line;
    line << "profile: no estimator step";
    line.print();
    return;
  }
  const std::uint64_t step_counts = g_totals.counts[static_cast<std::size_t>(Section::kStep)];
  for (std::size_t index = 0; index < kSections; ++index) {
    const std::uint64_t calls = g_totals.calls[index];
    const std::uint64_t instructions = g_totals.counts[index] * kInstructionsPerCount;
    const std::uint64_t permille = step_counts == 0U ? 0U : g_totals.counts[index] * 1000U / step_counts;
    ConsoleLine line;
    line << "profile: " << est::profile::to_string(static_cast<Section>(index)) << " calls " << calls
         << " instructions/call " << (calls == 0U ? 0U : instructions / calls) << " instructions/step "
         << instructions / steps << " share " << permille / 10U << "." << permille % 10U << " %";
    line.print();
  }
}

}  // namespace mu::target

namespace mu::est::profile {

void enter(Section section) {
  target::g_totals.started_at[static_cast<std::size_t>(section)] = board::cycle_timer().now();
}

void leave(Section section) {
  const auto index = static_cast<std::size_t>(section);
  target::g_totals.counts[index] += board::cycle_timer().now() - target::g_totals.started_at[index];
  ++target::g_totals.calls[index];
}

}  // namespace mu::est::profile
