// mu_fw_slcan: the ECU as it runs on a vehicle controller, in real time on the board's timer, with its
// CAN bus carried as slcan (Lawicel ASCII) lines over UART0. Under QEMU the UART is a Unix socket on the
// host (-chardev socket,... -serial chardev:...), into which tests/target/slcan_stream.py streams a
// scenario log and from which it collects the ECU's frames.
//
// The main loop sleeps (WFI) until the next tick's release on the timer clock, woken at the release by a
// one-shot timer interrupt (board/wakeup_timer), then runs one Ecu::tick; a late wake-up drops the grid
// points it passed (app/tick_schedule).
// Received bytes wait in the UART driver's interrupt-filled ring until the drain task reads them.

#include <cstdint>

#include "app/ecu.hpp"
#include "app/tick_schedule.hpp"
#include "board/cmsdk_uart.hpp"
#include "board/cycle_timer.hpp"
#include "board/registers.hpp"
#include "board/wakeup_timer.hpp"
#include "hal/calibration_store.hpp"
#include "hal/slcan_port.hpp"
#include "target/static_object.hpp"

namespace {

// 115 200 baud; QEMU's UART model ignores the rate, a board needs it.
constexpr std::uint32_t kBaudDivisor = mu::board::kSysclkHz / 115200u;

mu::target::StaticObject<mu::hal::SlcanPort> g_port;
mu::target::StaticObject<mu::fw::Ecu> g_ecu;
mu::est::Calibration<float> g_calibration;

}  // namespace

extern "C" int firmware_main() {
  mu::hal::CompiledInCalibration store;
  static_cast<void>(store.load(g_calibration));
  mu::board::CycleTimer& cycles = mu::board::cycle_timer();
  mu::board::CmsdkUart& uart = mu::board::uart0();
  cycles.start();
  const mu::board::TimerClock clock(cycles);
  uart.start(mu::board::kUart0, kBaudDivisor);
  auto& port = g_port.construct(uart, clock);
  auto& ecu = g_ecu.construct(port, clock, cycles, g_calibration);
  mu::board::start_wakeup_timer();

  std::int64_t release_us = clock.now_us();
  for (;;) {
    const mu::fw::Release next = mu::fw::next_release(release_us, clock.now_us(), mu::fw::kTickUs);
    release_us = next.at_us;
    mu::board::sleep_until(clock, release_us);
    ecu.tick(release_us);
  }
}
