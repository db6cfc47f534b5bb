#include "live_session.hpp"

#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <time.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

#include "app/ecu.hpp"
#include "app/tick_schedule.hpp"
#include "hal/host_clock.hpp"
#include "hal/socketcan_port.hpp"
#include "mu_ecu_dbc.hpp"
#include "status_line.hpp"

namespace mu::host {
namespace {

volatile std::sig_atomic_t g_stop_requested = 0;

extern "C" void request_stop(int /*signal*/) { g_stop_requested = 1; }

// Without SA_RESTART, so that a signal also ends the current sleep at once.
bool install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  return sigaction(SIGINT, &action, nullptr) == 0 && sigaction(SIGTERM, &action, nullptr) == 0;
}

// A real-time priority keeps the tick on time when other processes (a logger, a replay tool) compete
// for the CPU; locked memory keeps page faults out of the cycle.
bool enter_real_time(int priority) {
  sched_param parameters{};
  parameters.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &parameters) != 0) {
    std::fprintf(stderr, "mu_ecu: cannot run under SCHED_FIFO priority %d: %s (needs CAP_SYS_NICE)\n",
                 priority, std::strerror(errno));
    return false;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    std::fprintf(stderr, "mu_ecu: cannot lock memory: %s\n", std::strerror(errno));
    return false;
  }
  return true;
}

template <typename Message>
constexpr hal::socketcan::RxId rx_id() {
  return hal::socketcan::RxId{Message::kFrameId, Message::kIsExtended};
}

// The six input frames of docs/can_interface.md 2.1: nothing else reaches the ECU's socket.
constexpr std::array<hal::socketcan::RxId, 6> kInputIds = {
    rx_id<can::ESC_WheelSpeeds_F>(), rx_id<can::ESC_WheelSpeeds_R>(), rx_id<can::ESC_VehicleDynamics>(),
    rx_id<can::SAS_SteeringWheel>(), rx_id<can::PT_WheelTorques>(),   rx_id<can::INS_Velocity>()};

void sleep_until_us(std::int64_t release_us) {
  timespec release{};
  release.tv_sec = static_cast<time_t>(release_us / 1000000);
  release.tv_nsec = static_cast<long>((release_us % 1000000) * 1000);
  while (g_stop_requested == 0 &&
         clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &release, nullptr) == EINTR) {
  }
}

void print_status(std::int64_t elapsed_us, const fw::EcuDiagnostics& diagnostics,
                  const hal::SocketCanPort& port, std::uint64_t dropped_releases) {
  const hal::SocketCanPort::Counters& c = port.counters();
  std::fprintf(stderr,
               "mu_ecu %s | sock rx %zu dropped %u invalid %zu err-frames %zu rx-err %zu late-ticks %llu\n",
               format_status(elapsed_us, diagnostics).c_str(), c.rx_frames, c.rx_dropped, c.rx_invalid,
               c.error_frames, c.rx_errors, static_cast<unsigned long long>(dropped_releases));
}

int report_open_failure(const std::string& interface, const hal::OpenResult& result) {
  std::fprintf(stderr, "mu_ecu: cannot open CAN interface '%s': %s", interface.c_str(),
               hal::describe(result.status));
  if (result.error_number != 0) {
    std::fprintf(stderr, " [%s: %s]", result.operation, std::strerror(result.error_number));
  }
  std::fprintf(stderr, "\n");
  return 1;
}

}  // namespace

int run_live_session(const Options& options, const est::Calibration<float>& calibration) {
  hal::SocketCanPort port;
  const hal::OpenResult opened = port.open(options.can_interface.c_str(), kInputIds.data(), kInputIds.size());
  if (opened.status != hal::OpenStatus::kOk) {
    return report_open_failure(options.can_interface, opened);
  }
  if (options.rt_priority != 0 && !enter_real_time(options.rt_priority)) {
    return 1;
  }
  if (!install_stop_handlers()) {
    std::fprintf(stderr, "mu_ecu: cannot install signal handlers: %s\n", std::strerror(errno));
    return 1;
  }
  const hal::HostClock clock;
  const hal::HostCycleCounter cycles;
  fw::Ecu ecu(port, clock, cycles, calibration);
  std::fprintf(stderr, "mu_ecu: running on %s (1 ms tick)\n", options.can_interface.c_str());

  const std::int64_t start_us = clock.now_us();
  const std::int64_t stop_us = options.duration_us > 0 ? start_us + options.duration_us : INT64_MAX;
  // The first tick starts the ECU's millisecond grid at start_us; every tick is told its grid point, so a
  // wake-up up to a period late still runs as its own tick and reads the inputs of its grid time.
  std::int64_t release_us = start_us;
  ecu.tick(release_us);
  std::int64_t next_status_us = start_us + fw::kStatusPeriodUs;
  std::uint64_t dropped_releases = 0;
  while (g_stop_requested == 0) {
    const fw::Release next = fw::next_release(release_us, clock.now_us(), fw::kTickUs);
    release_us = next.at_us;
    dropped_releases += next.dropped;
    if (release_us >= stop_us) {
      break;
    }
    sleep_until_us(release_us);
    if (g_stop_requested != 0) {
      break;
    }
    ecu.tick(release_us);
    const std::int64_t now_us = clock.now_us();
    if (!options.quiet && now_us >= next_status_us) {
      print_status(now_us - start_us, ecu.diagnostics(), port, dropped_releases);
      next_status_us += fw::kStatusPeriodUs * (1 + (now_us - next_status_us) / fw::kStatusPeriodUs);
    }
  }
  print_status(clock.now_us() - start_us, ecu.diagnostics(), port, dropped_releases);
  std::fprintf(stderr, "mu_ecu: stopped\n");
  return 0;
}

}  // namespace mu::host
