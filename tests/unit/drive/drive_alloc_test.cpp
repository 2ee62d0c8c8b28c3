// The drive-side and master-side cycle allocate nothing after set-up.
#include <gtest/gtest.h>

#include <cstdlib>

#include "count_allocations.hpp"
#include "mrac/drive/drive_proxy.hpp"
#include "mrac/drive/sdo_client.hpp"
#include "mrac/drive_sim/simulated_drive.hpp"

namespace mrac::drive {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(DriveAllocations, CounterSeesAnAllocation) {
  const long before = counted_allocations();
  auto* value = new int(7);
  const long after = counted_allocations();
  delete value;
  EXPECT_EQ(after - before, 1);
}

TEST(DriveAllocations, SteadyStateCycleAllocatesNothing) {
  SimulatedDriveConfig config;
  config.node_id = 1;
  auto created = SimulatedDrive::create(config);
  ASSERT_TRUE(created.has_value());
  SimulatedDrive drive = *created;
  DriveProxy proxy(1, Mapping::kDefault);
  SdoClient client(1, 100 * kMs);
  drive.tick(0);
  drive.handle(encode_nmt(NmtCommand::kStart, 0), 0);
  drive.clear_tx_frames();

  const long before = counted_allocations();
  std::int64_t now_ns = 0;
  for (int cycle = 0; cycle < 2000; ++cycle) {
    now_ns += kMs;
    drive.tick(now_ns);
    drive.on_sync({cycle, 100.0, drive.voltage_v(), 0.2}, now_ns);
    for (const CanFrame& f : drive.tx_frames()) {
      proxy.handle(f, now_ns);
      client.handle(f);
    }
    drive.clear_tx_frames();
    proxy.close_cycle();
    const std::uint16_t cw = proxy.next_controlword(DriveRequest::kEnableOperation);
    drive.handle(encode_rpdo1(1, Rpdo1{cw, 1000}), now_ns);
    drive.handle(encode_heartbeat(kMasterNodeId, NmtState::kOperational), now_ns);
    if (auto request = client.read(0x6064, 0, now_ns)) {
      drive.handle(*request, now_ns);
    }
    client.tick(now_ns);
  }
  const long allocations = counted_allocations() - before;

  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(drive.state(), DriveState::kOperationEnabled);
  EXPECT_EQ(client.rx_counters().accepted, 1999u);  // every read but the last answered
}

}  // namespace
}  // namespace mrac::drive
