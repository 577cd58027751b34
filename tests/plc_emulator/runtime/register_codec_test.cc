// Checks the soft-PLC's register encoding against IEEE-754 bit patterns and two's complement
// (closed form), and against the gateway's independent codec (config/loader/register_map.h),
// since the two ends of the wire must agree for every type and word order.
#include "plc_emulator/runtime/register_codec.h"

#include <random>

#include <gtest/gtest.h>

#include "config/loader/register_map.h"

namespace hils::plc {
namespace {

RegisterSpec Spec(RegType t, WordOrder w = WordOrder::kAbcd, double scale = 1, double offset = 0) {
  RegisterSpec s;
  s.type = t;
  s.word_order = w;
  s.scale = scale;
  s.offset = offset;
  return s;
}

TEST(RegisterCodec, RealWordOrdersMatchIeeeBitPattern) {
  // pi as IEEE-754 single = 0x40490FDB.
  uint16_t r[2];
  EncodeRegisters(Spec(RegType::kReal, WordOrder::kAbcd), 3.14159265358979, r);
  EXPECT_EQ(r[0], 0x4049);
  EXPECT_EQ(r[1], 0x0FDB);
  EncodeRegisters(Spec(RegType::kReal, WordOrder::kCdab), 3.14159265358979, r);
  EXPECT_EQ(r[0], 0x0FDB);
  EXPECT_EQ(r[1], 0x4049);
  EncodeRegisters(Spec(RegType::kReal, WordOrder::kBadc), 3.14159265358979, r);
  EXPECT_EQ(r[0], 0x4940);
  EXPECT_EQ(r[1], 0xDB0F);
  EncodeRegisters(Spec(RegType::kReal, WordOrder::kDcba), 3.14159265358979, r);
  EXPECT_EQ(r[0], 0xDB0F);
  EXPECT_EQ(r[1], 0x4940);
  const uint16_t one[2] = {0x3F80, 0x0000};  // 1.0f
  EXPECT_EQ(DecodeRegisters(Spec(RegType::kReal), one), 1.0);
}

TEST(RegisterCodec, LrealAbcdIsBigEndian) {
  // 1.0 as IEEE-754 double = 0x3FF0000000000000; -2.5 = 0xC004000000000000.
  uint16_t r[4];
  EncodeRegisters(Spec(RegType::kLreal), -2.5, r);
  EXPECT_EQ(r[0], 0xC004);
  EXPECT_EQ(r[1], 0);
  EXPECT_EQ(r[3], 0);
  EncodeRegisters(Spec(RegType::kLreal, WordOrder::kCdab), 1.0, r);
  EXPECT_EQ(r[3], 0x3FF0);
  EXPECT_EQ(DecodeRegisters(Spec(RegType::kLreal, WordOrder::kCdab), r), 1.0);
}

TEST(RegisterCodec, IntegersTwosComplementScaledAndSaturated) {
  uint16_t r[2];
  EncodeRegisters(Spec(RegType::kDint), -2, r);
  EXPECT_EQ(r[0], 0xFFFF);
  EXPECT_EQ(r[1], 0xFFFE);
  EncodeRegisters(Spec(RegType::kInt, WordOrder::kAbcd, 0.01), 1.234, r);
  EXPECT_EQ(r[0], 123);
  EncodeRegisters(Spec(RegType::kInt, WordOrder::kAbcd, 0.01), -1.0, r);
  EXPECT_EQ(r[0], static_cast<uint16_t>(-100));
  EXPECT_DOUBLE_EQ(DecodeRegisters(Spec(RegType::kInt, WordOrder::kAbcd, 0.01), r), -1.0);
  EncodeRegisters(Spec(RegType::kInt), 1e9, r);
  EXPECT_EQ(r[0], 0x7FFF);
  EncodeRegisters(Spec(RegType::kUint), -5, r);
  EXPECT_EQ(r[0], 0);
  EncodeRegisters(Spec(RegType::kUint, WordOrder::kAbcd, 1, 100), 150, r);  // raw = 50
  EXPECT_EQ(r[0], 50);
  EncodeRegisters(Spec(RegType::kUdint), 70000, r);
  EXPECT_EQ(r[0], 1);
  EXPECT_EQ(r[1], 70000 - 65536);
}

TEST(RegisterCodec, AgreesWithGatewayCodecForEveryTypeAndOrder) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-30000, 30000);
  const std::pair<RegType, modbus::DataType> types[] = {
      {RegType::kInt, modbus::DataType::kInt},   {RegType::kUint, modbus::DataType::kUint},
      {RegType::kDint, modbus::DataType::kDint}, {RegType::kUdint, modbus::DataType::kUdint},
      {RegType::kReal, modbus::DataType::kReal}, {RegType::kLreal, modbus::DataType::kLreal}};
  const std::pair<WordOrder, modbus::WordOrder> orders[] = {
      {WordOrder::kAbcd, modbus::WordOrder::kABCD},
      {WordOrder::kCdab, modbus::WordOrder::kCDAB},
      {WordOrder::kBadc, modbus::WordOrder::kBADC},
      {WordOrder::kDcba, modbus::WordOrder::kDCBA}};
  for (const auto& [t, ct] : types) {
    for (const auto& [w, cw] : orders) {
      for (double scale : {1.0, 0.1}) {
        const RegisterSpec s = Spec(t, w, scale, 0.0);
        config::RegisterEntry e;
        e.type = ct;
        e.word_order = cw;
        e.scale = scale;
        for (int k = 0; k < 200; ++k) {
          const double v = u(rng);
          uint16_t mine[4] = {}, theirs[4] = {};
          EncodeRegisters(s, v, mine);
          modbus::EncodeValue(e.Format(), v, std::span<uint16_t>(theirs, 4));
          for (int i = 0; i < RegisterCount(t); ++i) {
            ASSERT_EQ(mine[i], theirs[i]) << TypeName(t) << " order " << static_cast<int>(w)
                                          << " value " << v << " word " << i;
          }
          EXPECT_EQ(
              DecodeRegisters(s, mine),
              modbus::DecodeValue(e.Format(), std::span<const uint16_t>(theirs, RegisterCount(t))));
        }
      }
    }
  }
}

}  // namespace
}  // namespace hils::plc
