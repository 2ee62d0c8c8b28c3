// The cost of the drive layer per control cycle: four simulated drives and the gateway's four
// proxies, with every frame encoded and decoded once.
#include <benchmark/benchmark.h>

#include <array>
#include <optional>

#include "mrac/drive/drive_proxy.hpp"
#include "mrac/drive_sim/simulated_drive.hpp"

namespace mrac::drive {
namespace {

constexpr std::int64_t kPeriodNs = 1'000'000;

void BM_FourDriveCycle(benchmark::State& state) {
  const auto mapping = static_cast<Mapping>(state.range(0));
  std::array<std::optional<SimulatedDrive>, 4> drives;
  std::array<std::optional<DriveProxy>, 4> proxies;
  for (std::uint8_t i = 0; i < 4; ++i) {
    SimulatedDriveConfig config;
    config.node_id = static_cast<std::uint8_t>(i + 1);
    config.mapping = mapping;
    drives[i].emplace(*SimulatedDrive::create(config));
    proxies[i].emplace(config.node_id, mapping);
    drives[i]->tick(0);
    drives[i]->handle(encode_nmt(NmtCommand::kStart, 0), 0);
  }
  std::int64_t now_ns = 0;
  for (auto _ : state) {
    now_ns += kPeriodNs;
    std::array<std::int16_t, 4> voltages_mv{};
    for (std::size_t i = 0; i < 4; ++i) {
      drives[i]->tick(now_ns);
      drives[i]->on_sync({static_cast<std::int32_t>(now_ns / kPeriodNs), 10.0, 1.0, 0.1}, now_ns);
      for (const CanFrame& f : drives[i]->tx_frames()) {
        proxies[i]->handle(f, now_ns);
      }
      drives[i]->clear_tx_frames();
      proxies[i]->close_cycle();
      const std::uint16_t cw = proxies[i]->next_controlword(DriveRequest::kEnableOperation);
      voltages_mv[i] = 1000;
      if (mapping == Mapping::kDefault) {
        drives[i]->handle(encode_rpdo1(proxies[i]->node_id(), Rpdo1{cw, 1000}), now_ns);
      } else if (proxies[i]->controlword_changed()) {
        drives[i]->handle(encode_controlword_rpdo(proxies[i]->node_id(), cw), now_ns);
      }
    }
    if (mapping == Mapping::kPacked) {
      const CanFrame shared = encode_packed_rpdo(voltages_mv);
      for (auto& drive : drives) {
        drive->handle(shared, now_ns);
      }
    }
    benchmark::DoNotOptimize(drives[3]->voltage_v());
  }
  state.SetLabel(mapping == Mapping::kDefault ? "default mapping" : "packed mapping");
}
BENCHMARK(BM_FourDriveCycle)->Arg(0)->Arg(1);

void BM_DecodeTpdo1(benchmark::State& state) {
  const CanFrame frame = encode_tpdo1(3, Tpdo1{0x0237, -123456, 2500});
  Tpdo1 out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(decode_tpdo1(frame, 3, out));
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_DecodeTpdo1);

}  // namespace
}  // namespace mrac::drive
