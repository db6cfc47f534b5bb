// Bus state from error frames, with the frames built from the kernel's own constants (linux/can/error.h)
// the way drivers report state changes (can_change_state, can_bus_off, can_restart in drivers/net/can/dev).

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>

#include <cstdint>

#include "hal/can_error_frame.hpp"

namespace mu::hal {
namespace {

CanFrame error_frame(std::uint32_t classes, std::uint8_t controller_status = 0) {
  CanFrame frame{};
  frame.id = classes;
  frame.flags = CanFrame::kError;
  frame.len = CAN_ERR_DLC;
  frame.data[1] = controller_status;
  return frame;
}

using can_error::next_bus_state;

TEST(hal, ErrorFramesWalkTheControllerStatesUpAndDown) {
  BusState state = BusState::kErrorActive;
  state = next_bus_state(state, error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING));
  EXPECT_EQ(state, BusState::kErrorWarning);
  state = next_bus_state(state, error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE));
  EXPECT_EQ(state, BusState::kErrorPassive);
  state = next_bus_state(state, error_frame(CAN_ERR_BUSOFF));
  EXPECT_EQ(state, BusState::kBusOff);
  state = next_bus_state(state, error_frame(CAN_ERR_RESTARTED));
  EXPECT_EQ(state, BusState::kErrorActive);
  state = next_bus_state(state, error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING));
  EXPECT_EQ(state, BusState::kErrorWarning);
  state = next_bus_state(state, error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE));
  EXPECT_EQ(state, BusState::kErrorActive);
}

TEST(hal, ErrorFrameReportsTheWorseOfRxAndTxSides) {
  EXPECT_EQ(next_bus_state(BusState::kErrorActive,
                           error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_PASSIVE)),
            BusState::kErrorPassive);
}

TEST(hal, ErrorFramesWithoutStateInformationKeepTheState) {
  for (const BusState state : {BusState::kErrorActive, BusState::kErrorWarning, BusState::kErrorPassive,
                               BusState::kBusOff, BusState::kUnknown}) {
    EXPECT_EQ(next_bus_state(state, error_frame(CAN_ERR_ACK)), state);
    EXPECT_EQ(next_bus_state(state, error_frame(CAN_ERR_TX_TIMEOUT)), state);
    EXPECT_EQ(next_bus_state(state, error_frame(CAN_ERR_PROT | CAN_ERR_BUSERROR)), state);
    EXPECT_EQ(next_bus_state(state, error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW)), state);
    CanFrame data_frame{};
    data_frame.id = CAN_ERR_BUSOFF;  // the class bits without the error flag are just an identifier
    data_frame.len = 8;
    EXPECT_EQ(next_bus_state(state, data_frame), state);
  }
}

TEST(hal, BusOffDominatesAndRestartIsRefinedByTheControllerStatus) {
  EXPECT_EQ(next_bus_state(BusState::kErrorActive,
                           error_frame(CAN_ERR_CRTL | CAN_ERR_BUSOFF, CAN_ERR_CRTL_TX_PASSIVE)),
            BusState::kBusOff);
  EXPECT_EQ(next_bus_state(BusState::kBusOff,
                           error_frame(CAN_ERR_RESTARTED | CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING)),
            BusState::kErrorWarning);
  EXPECT_EQ(next_bus_state(BusState::kUnknown, error_frame(CAN_ERR_RESTARTED)), BusState::kErrorActive);
}

TEST(hal, ControllerStatusNeedsItsByte) {
  CanFrame short_frame = error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE);
  short_frame.len = 1;  // data[1] is not part of the frame
  EXPECT_EQ(next_bus_state(BusState::kErrorActive, short_frame), BusState::kErrorActive);
}

TEST(hal, SubscribedErrorClassesCoverEveryStateChange) {
  for (const std::uint32_t needed : {CAN_ERR_CRTL, CAN_ERR_BUSOFF, CAN_ERR_RESTARTED}) {
    EXPECT_NE(can_error::kSubscribedClasses & needed, 0U) << needed;
  }
  EXPECT_EQ(can_error::kSubscribedClasses & CAN_ERR_BUSERROR, 0U);  // one per bit error: a flood
}

}  // namespace
}  // namespace mu::hal
