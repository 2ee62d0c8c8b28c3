#include "mrac/drive/pdo.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "frame_helpers.hpp"

namespace mrac::drive {
namespace {

using test::frame;
using test::same_frame;

TEST(DefaultMapping, Rpdo1IsControlwordThenMillivolts) {
  // 0x000F, -1234 mV = 0xFB2E
  EXPECT_TRUE(
      same_frame(encode_rpdo1(2, Rpdo1{0x000F, -1234}), frame(0x202, {0x0F, 0x00, 0x2E, 0xFB})));
  Rpdo1 out;
  ASSERT_EQ(decode_rpdo1(frame(0x203, {0x06, 0x00, 0x88, 0x13}), 3, out), DecodeStatus::kOk);
  EXPECT_EQ(out.controlword, 0x0006);
  EXPECT_EQ(out.target_voltage_mv, 5000);
}

TEST(DefaultMapping, Rpdo1ClampsToFiveVolts) {
  EXPECT_TRUE(same_frame(encode_rpdo1(1, Rpdo1{0x000F, 7000}),
                         frame(0x201, {0x0F, 0x00, 0x88, 0x13})));  // 5000
  EXPECT_TRUE(same_frame(encode_rpdo1(1, Rpdo1{0x000F, -32768}),
                         frame(0x201, {0x0F, 0x00, 0x78, 0xEC})));  // -5000
  EXPECT_EQ(voltage_to_mv(12.0), 5000);
  EXPECT_EQ(voltage_to_mv(-0.0015), -2);
  EXPECT_EQ(voltage_to_mv(0.0004), 0);
}

TEST(DefaultMapping, Tpdo1IsStatuswordPositionVoltage) {
  // 0x0237, -100000 counts = 0xFFFE7960, 4999 mV = 0x1387
  EXPECT_TRUE(same_frame(encode_tpdo1(4, Tpdo1{0x0237, -100000, 4999}),
                         frame(0x184, {0x37, 0x02, 0x60, 0x79, 0xFE, 0xFF, 0x87, 0x13})));
  Tpdo1 out;
  ASSERT_EQ(decode_tpdo1(frame(0x181, {0x40, 0x02, 0x01, 0x00, 0x00, 0x80, 0x00, 0x80}), 1, out),
            DecodeStatus::kOk);
  EXPECT_EQ(out.statusword, 0x0240);
  EXPECT_EQ(out.position_counts, static_cast<std::int32_t>(0x80000001u));
  EXPECT_EQ(out.voltage_mv, -32768);
}

TEST(DefaultMapping, Tpdo2IsVelocityThenCurrent) {
  // 300000 counts/s = 0x000493E0, -1500 mA = 0xFA24
  EXPECT_TRUE(same_frame(encode_tpdo2(1, Tpdo2{300000, -1500}),
                         frame(0x281, {0xE0, 0x93, 0x04, 0x00, 0x24, 0xFA})));
  Tpdo2 out;
  ASSERT_EQ(decode_tpdo2(encode_tpdo2(3, Tpdo2{-7, 250}), 3, out), DecodeStatus::kOk);
  EXPECT_EQ(out.velocity_counts_s, -7);
  EXPECT_EQ(out.current_ma, 250);
}

TEST(DefaultMapping, DecodersCheckIdAndExactLength) {
  Rpdo1 rpdo;
  Tpdo1 tpdo1;
  Tpdo2 tpdo2;
  EXPECT_EQ(decode_rpdo1(frame(0x201, {0x0F, 0x00, 0x00}), 1, rpdo), DecodeStatus::kWrongDlc);
  EXPECT_EQ(decode_rpdo1(frame(0x201, {0x0F, 0, 0, 0, 0}), 1, rpdo), DecodeStatus::kWrongDlc);
  EXPECT_EQ(decode_rpdo1(frame(0x202, {0x0F, 0, 0, 0}), 1, rpdo), DecodeStatus::kWrongId);
  EXPECT_EQ(decode_tpdo1(frame(0x181, {0, 0, 0, 0, 0, 0, 0}), 1, tpdo1), DecodeStatus::kWrongDlc);
  EXPECT_EQ(decode_tpdo2(frame(0x281, {0, 0, 0, 0, 0, 0, 0, 0}), 1, tpdo2),
            DecodeStatus::kWrongDlc);
}

TEST(PackedMapping, SharedRpdoCarriesOneSlicePerJoint) {
  // joints 1-4: 1000, -1000, 5000 (clamped from 6000), 0
  const CanFrame shared = encode_packed_rpdo({1000, -1000, 6000, 0});
  EXPECT_TRUE(same_frame(shared, frame(0x200, {0xE8, 0x03, 0x18, 0xFC, 0x88, 0x13, 0x00, 0x00})));
  std::int16_t mv = 0;
  ASSERT_EQ(decode_packed_rpdo(shared, 2, mv), DecodeStatus::kOk);
  EXPECT_EQ(mv, -1000);
  ASSERT_EQ(decode_packed_rpdo(shared, 3, mv), DecodeStatus::kOk);
  EXPECT_EQ(mv, 5000);
  EXPECT_EQ(decode_packed_rpdo(shared, 5, mv), DecodeStatus::kWrongId);
  EXPECT_EQ(decode_packed_rpdo(frame(0x200, {0, 0, 0, 0}), 1, mv), DecodeStatus::kWrongDlc);
}

TEST(PackedMapping, ControlwordRpdoIsTwoBytes) {
  EXPECT_TRUE(same_frame(encode_controlword_rpdo(3, 0x0080), frame(0x203, {0x80, 0x00})));
  std::uint16_t cw = 0;
  ASSERT_EQ(decode_controlword_rpdo(frame(0x204, {0x0F, 0x00}), 4, cw), DecodeStatus::kOk);
  EXPECT_EQ(cw, 0x000F);
  EXPECT_EQ(decode_controlword_rpdo(frame(0x204, {0x0F, 0x00, 0, 0}), 4, cw),
            DecodeStatus::kWrongDlc);
}

TEST(PackedMapping, TpdoScalesVelocityByEightCountsPerLsb) {
  // 0x0237, 123456 counts = 0x0001E240, 8000 counts/s -> 1000 LSB = 0x03E8
  EXPECT_TRUE(same_frame(encode_packed_tpdo(1, PackedTpdo{0x0237, 123456, 8000}),
                         frame(0x181, {0x37, 0x02, 0x40, 0xE2, 0x01, 0x00, 0xE8, 0x03})));
  PackedTpdo out;
  ASSERT_EQ(decode_packed_tpdo(encode_packed_tpdo(2, PackedTpdo{0x0233, -5, -8003}), 2, out),
            DecodeStatus::kOk);
  EXPECT_EQ(out.position_counts, -5);
  EXPECT_EQ(out.velocity_counts_s, -8000);  // quantised to 8 counts/s
}

TEST(PackedMapping, VelocityRoundsAndSaturates) {
  EXPECT_EQ(pack_velocity(12), 2);  // 1.5 LSB rounds away from zero
  EXPECT_EQ(pack_velocity(-12), -2);
  EXPECT_EQ(pack_velocity(3), 0);
  EXPECT_EQ(pack_velocity(262136), 32767);
  EXPECT_EQ(pack_velocity(10'000'000), 32767);
  EXPECT_EQ(pack_velocity(-10'000'000), -32767);
  EXPECT_EQ(unpack_velocity(32767), 262136);
}

TEST(Saturation, FeedbackFieldsSaturateInsteadOfWrapping) {
  EXPECT_EQ(saturate_i16(40000.0), 32767);
  EXPECT_EQ(saturate_i16(-40000.0), -32768);
  EXPECT_EQ(saturate_i16(1.5), 2);
  EXPECT_EQ(saturate_i32(1e12), 2147483647);
  EXPECT_EQ(saturate_i32(std::nan("")), 0);
  bool clamped = false;
  EXPECT_EQ(clamp_voltage_mv(-6000, clamped), -5000);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(clamp_voltage_mv(4999, clamped), 4999);
  EXPECT_FALSE(clamped);
}

}  // namespace
}  // namespace mrac::drive
