#pragma once
// The target's implementation of the estimator's profiling probes (estimator/profile.hpp), for the
// mu_fw_profile image: per section, the cycle-timer counts and the calls, reported at the end of a replay.

#include <cstdint>

namespace mu::target {

// Prints one line per section: calls, instructions per call and per step (40 per timer count under QEMU
// -icount shift=0), and the share of the whole step.
void print_profile(std::uint32_t steps);

}  // namespace mu::target
