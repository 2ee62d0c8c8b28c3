#include "mrac/drive/cia402.hpp"

#include <gtest/gtest.h>

#include <map>
#include <utility>

namespace mrac::drive {
namespace {

using S = DriveState;
using C = DriveCommand;

constexpr S kStates[] = {
    S::kNotReadyToSwitchOn, S::kSwitchOnDisabled, S::kReadyToSwitchOn,     S::kSwitchedOn,
    S::kOperationEnabled,   S::kQuickStopActive,  S::kFaultReactionActive, S::kFault};
constexpr C kCommands[] = {
    C::kNone,           C::kShutdown,  C::kSwitchOn,         C::kEnableOperation,
    C::kDisableVoltage, C::kQuickStop, C::kDisableOperation, C::kFaultReset};

// Every legal command-driven transition of CiA 402 figure 8; everything else is ignored.
std::map<std::pair<S, C>, S> legal_transitions(bool quick_stop_can_resume) {
  std::map<std::pair<S, C>, S> legal = {
      {{S::kSwitchOnDisabled, C::kShutdown}, S::kReadyToSwitchOn},         // 2
      {{S::kReadyToSwitchOn, C::kSwitchOn}, S::kSwitchedOn},               // 3
      {{S::kReadyToSwitchOn, C::kEnableOperation}, S::kOperationEnabled},  // 3+4
      {{S::kSwitchedOn, C::kEnableOperation}, S::kOperationEnabled},       // 4
      {{S::kOperationEnabled, C::kDisableOperation}, S::kSwitchedOn},      // 5
      {{S::kSwitchedOn, C::kShutdown}, S::kReadyToSwitchOn},               // 6
      {{S::kReadyToSwitchOn, C::kDisableVoltage}, S::kSwitchOnDisabled},   // 7
      {{S::kReadyToSwitchOn, C::kQuickStop}, S::kSwitchOnDisabled},        // 7
      {{S::kOperationEnabled, C::kShutdown}, S::kReadyToSwitchOn},         // 8
      {{S::kOperationEnabled, C::kDisableVoltage}, S::kSwitchOnDisabled},  // 9
      {{S::kSwitchedOn, C::kDisableVoltage}, S::kSwitchOnDisabled},        // 10
      {{S::kSwitchedOn, C::kQuickStop}, S::kSwitchOnDisabled},             // 10
      {{S::kOperationEnabled, C::kQuickStop}, S::kQuickStopActive},        // 11
      {{S::kQuickStopActive, C::kDisableVoltage}, S::kSwitchOnDisabled},   // 12
      {{S::kFault, C::kFaultReset}, S::kSwitchOnDisabled},                 // 15
  };
  if (quick_stop_can_resume) {
    legal[{S::kQuickStopActive, C::kEnableOperation}] = S::kOperationEnabled;  // 16
  }
  return legal;
}

TEST(Cia402Table, EveryCommandFromEveryState) {
  for (const bool can_resume : {false, true}) {
    const auto legal = legal_transitions(can_resume);
    int legal_seen = 0;
    for (const S state : kStates) {
      for (const C command : kCommands) {
        const auto next = next_state(state, command, can_resume);
        const auto it = legal.find({state, command});
        if (it == legal.end()) {
          EXPECT_FALSE(next.has_value())
              << to_string(command) << " must be ignored in " << to_string(state);
        } else {
          ++legal_seen;
          ASSERT_TRUE(next.has_value())
              << to_string(command) << " must be legal in " << to_string(state);
          EXPECT_EQ(*next, it->second) << to_string(command) << " from " << to_string(state);
        }
      }
    }
    EXPECT_EQ(legal_seen, can_resume ? 16 : 15);
  }
}

TEST(Controlword, LowNibbleDecodesPerCia402Table) {
  // bits 3..0 -> command, outside Operation enabled (bit 7 clear)
  const C expected[16] = {
      C::kDisableVoltage, C::kDisableVoltage, C::kQuickStop, C::kQuickStop,
      C::kDisableVoltage, C::kDisableVoltage, C::kShutdown,  C::kSwitchOn,
      C::kDisableVoltage, C::kDisableVoltage, C::kQuickStop, C::kQuickStop,
      C::kDisableVoltage, C::kDisableVoltage, C::kShutdown,  C::kEnableOperation,
  };
  for (std::uint16_t word = 0; word < 16; ++word) {
    EXPECT_EQ(decode_controlword(word, 0, S::kSwitchedOn), expected[word]) << "word " << word;
    // the high byte (manufacturer and mode-specific bits) does not change the command
    EXPECT_EQ(decode_controlword(static_cast<std::uint16_t>(word | 0x7F00), 0, S::kSwitchedOn),
              expected[word]);
  }
}

TEST(Controlword, SwitchOnWordIsDisableOperationWhenEnabled) {
  EXPECT_EQ(decode_controlword(0x0007, 0x000F, S::kOperationEnabled), C::kDisableOperation);
  EXPECT_EQ(decode_controlword(0x0007, 0x0006, S::kReadyToSwitchOn), C::kSwitchOn);
}

TEST(Controlword, FaultResetActsOnRisingEdgeOnly) {
  EXPECT_EQ(decode_controlword(0x0080, 0x0000, S::kFault), C::kFaultReset);
  EXPECT_EQ(decode_controlword(0x008F, 0x000F, S::kFault), C::kFaultReset);
  EXPECT_EQ(decode_controlword(0x0080, 0x0080, S::kFault), C::kNone);
  EXPECT_EQ(decode_controlword(0x008F, 0x0080, S::kOperationEnabled), C::kNone);
}

TEST(Controlword, StandardWords) {
  EXPECT_EQ(controlword_for(C::kShutdown), 0x0006);
  EXPECT_EQ(controlword_for(C::kSwitchOn), 0x0007);
  EXPECT_EQ(controlword_for(C::kEnableOperation), 0x000F);
  EXPECT_EQ(controlword_for(C::kDisableVoltage), 0x0000);
  EXPECT_EQ(controlword_for(C::kQuickStop), 0x0002);
  EXPECT_EQ(controlword_for(C::kDisableOperation), 0x0007);
  EXPECT_EQ(controlword_for(C::kFaultReset), 0x0080);
  for (const C command : kCommands) {
    if (command == C::kNone || command == C::kFaultReset) {
      continue;
    }
    const S state = command == C::kDisableOperation ? S::kOperationEnabled : S::kSwitchedOn;
    EXPECT_EQ(decode_controlword(controlword_for(command), 0, state), command);
  }
}

TEST(Statusword, StateBitsPerCia402) {
  EXPECT_EQ(statusword_for(S::kNotReadyToSwitchOn), 0x0000);
  EXPECT_EQ(statusword_for(S::kSwitchOnDisabled), 0x0040);
  EXPECT_EQ(statusword_for(S::kReadyToSwitchOn), 0x0031);
  EXPECT_EQ(statusword_for(S::kSwitchedOn), 0x0033);
  EXPECT_EQ(statusword_for(S::kOperationEnabled), 0x0037);
  EXPECT_EQ(statusword_for(S::kQuickStopActive), 0x0017);
  EXPECT_EQ(statusword_for(S::kFaultReactionActive), 0x001F);
  EXPECT_EQ(statusword_for(S::kFault), 0x0008);
  for (const S state : kStates) {
    EXPECT_EQ(state_from_statusword(statusword_for(state)), state);
    EXPECT_EQ(state_from_statusword(static_cast<std::uint16_t>(statusword_for(state) | 0xFE80U)),
              state);  // bits outside the state pattern do not matter
  }
}

TEST(Statusword, DecodesTypicalDriveWords) {
  EXPECT_EQ(state_from_statusword(0x0250), S::kSwitchOnDisabled);
  EXPECT_EQ(state_from_statusword(0x0670), S::kSwitchOnDisabled);
  EXPECT_EQ(state_from_statusword(0x0231), S::kReadyToSwitchOn);
  EXPECT_EQ(state_from_statusword(0x0233), S::kSwitchedOn);
  EXPECT_EQ(state_from_statusword(0x1637), S::kOperationEnabled);
  EXPECT_EQ(state_from_statusword(0x0217), S::kQuickStopActive);
  EXPECT_EQ(state_from_statusword(0x0218), S::kFault);
  EXPECT_EQ(state_from_statusword(0x0001), std::nullopt);
  EXPECT_EQ(state_from_statusword(0x0047), std::nullopt);
}

}  // namespace
}  // namespace mrac::drive
