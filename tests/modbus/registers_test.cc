// The register codec against closed forms: IEEE-754 bit patterns and two's complement written
// out by hand, for every word order; rounding and saturation of integer types.
// 1.0f = 0x3F800000, 1.5f = 0x3FC00000, pi (float) = 0x40490FDB; 1.0 (double) =
// 0x3FF0000000000000, -2.25 = 0xC002000000000000, -2.5 = 0xC004000000000000.
#include "modbus/registers.h"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "modbus/spec.h"

namespace hils::modbus {
namespace {

using ::testing::ElementsAre;

constexpr WordOrder kOrders[] = {WordOrder::kABCD, WordOrder::kCDAB, WordOrder::kBADC,
                                 WordOrder::kDCBA};

ValueFormat Format(DataType t, WordOrder w = WordOrder::kABCD, double scale = 1,
                   double offset = 0) {
  return ValueFormat{t, w, scale, offset};
}

TEST(Registers, WordOrdersOfA16BitValue) {
  EXPECT_EQ(EncodeU16(0x1122, WordOrder::kABCD), 0x1122);
  EXPECT_EQ(EncodeU16(0x1122, WordOrder::kCDAB), 0x1122);
  EXPECT_EQ(EncodeU16(0x1122, WordOrder::kBADC), 0x2211);
  EXPECT_EQ(EncodeU16(0x1122, WordOrder::kDCBA), 0x2211);
  for (auto o : kOrders) EXPECT_EQ(DecodeU16(EncodeU16(0xBEEF, o), o), 0xBEEF);
}

TEST(Registers, WordOrdersOfA32BitValue) {
  uint16_t w[2];
  EncodeU32(0x11223344u, WordOrder::kABCD, w);
  EXPECT_THAT(w, ElementsAre(0x1122, 0x3344));
  EncodeU32(0x11223344u, WordOrder::kCDAB, w);
  EXPECT_THAT(w, ElementsAre(0x3344, 0x1122));
  EncodeU32(0x11223344u, WordOrder::kBADC, w);
  EXPECT_THAT(w, ElementsAre(0x2211, 0x4433));
  EncodeU32(0x11223344u, WordOrder::kDCBA, w);
  EXPECT_THAT(w, ElementsAre(0x4433, 0x2211));
  for (auto o : kOrders) {
    EncodeU32(0xDEADBEEFu, o, w);
    EXPECT_EQ(DecodeU32(w, o), 0xDEADBEEFu);
  }
}

TEST(Registers, WordOrdersOfA64BitValue) {
  uint16_t w[4];
  EncodeU64(0x1122334455667788u, WordOrder::kABCD, w);
  EXPECT_THAT(w, ElementsAre(0x1122, 0x3344, 0x5566, 0x7788));
  EncodeU64(0x1122334455667788u, WordOrder::kCDAB, w);
  EXPECT_THAT(w, ElementsAre(0x7788, 0x5566, 0x3344, 0x1122));
  EncodeU64(0x1122334455667788u, WordOrder::kBADC, w);
  EXPECT_THAT(w, ElementsAre(0x2211, 0x4433, 0x6655, 0x8877));
  EncodeU64(0x1122334455667788u, WordOrder::kDCBA, w);
  EXPECT_THAT(w, ElementsAre(0x8877, 0x6655, 0x4433, 0x2211));
  for (auto o : kOrders) {
    EncodeU64(0x0123456789ABCDEFu, o, w);
    EXPECT_EQ(DecodeU64(w, o), 0x0123456789ABCDEFu);
  }
}

TEST(Registers, RealWordOrdersMatchIeeeBitPattern) {
  uint16_t r[2];
  EncodeValue(Format(DataType::kReal, WordOrder::kABCD), 3.14159265358979, r);
  EXPECT_THAT(r, ElementsAre(0x4049, 0x0FDB));
  EncodeValue(Format(DataType::kReal, WordOrder::kCDAB), 3.14159265358979, r);
  EXPECT_THAT(r, ElementsAre(0x0FDB, 0x4049));
  EncodeValue(Format(DataType::kReal, WordOrder::kBADC), 3.14159265358979, r);
  EXPECT_THAT(r, ElementsAre(0x4940, 0xDB0F));
  EncodeValue(Format(DataType::kReal, WordOrder::kDCBA), 3.14159265358979, r);
  EXPECT_THAT(r, ElementsAre(0xDB0F, 0x4940));
  EncodeValue(Format(DataType::kReal), 1.0, r);
  EXPECT_THAT(r, ElementsAre(0x3F80, 0x0000));
  const uint16_t one[2] = {0x3F80, 0x0000};
  EXPECT_EQ(DecodeValue(Format(DataType::kReal), one), 1.0);
  EncodeValue(Format(DataType::kReal), 1.5, r);
  EXPECT_THAT(r, ElementsAre(0x3FC0, 0x0000));
  EncodeValue(Format(DataType::kReal, WordOrder::kCDAB), 1.5, r);
  EXPECT_THAT(r, ElementsAre(0x0000, 0x3FC0));
}

TEST(Registers, LrealMatchesIeeeBitPattern) {
  uint16_t r[4];
  EncodeValue(Format(DataType::kLreal), -2.5, r);
  EXPECT_THAT(r, ElementsAre(0xC004, 0, 0, 0));
  EncodeValue(Format(DataType::kLreal, WordOrder::kCDAB), 1.0, r);
  EXPECT_THAT(r, ElementsAre(0, 0, 0, 0x3FF0));
  EXPECT_EQ(DecodeValue(Format(DataType::kLreal, WordOrder::kCDAB), r), 1.0);
  EncodeValue(Format(DataType::kLreal), -2.25, r);
  EXPECT_THAT(r, ElementsAre(0xC002, 0, 0, 0));
  EncodeValue(Format(DataType::kLreal, WordOrder::kDCBA), -2.25, r);
  EXPECT_THAT(r, ElementsAre(0, 0, 0, 0x02C0));
  EXPECT_DOUBLE_EQ(DecodeValue(Format(DataType::kLreal, WordOrder::kDCBA), r), -2.25);
}

TEST(Registers, IntegersTwosComplementScaledAndSaturated) {
  uint16_t r[2];
  EncodeValue(Format(DataType::kDint), -2, r);
  EXPECT_THAT(r, ElementsAre(0xFFFF, 0xFFFE));
  EncodeValue(Format(DataType::kDint, WordOrder::kCDAB), -2, r);
  EXPECT_THAT(r, ElementsAre(0xFFFE, 0xFFFF));
  EncodeValue(Format(DataType::kInt, WordOrder::kABCD, 0.01), 1.234, r);
  EXPECT_EQ(r[0], 123);
  EncodeValue(Format(DataType::kInt, WordOrder::kABCD, 0.01), -1.0, r);
  EXPECT_EQ(r[0], static_cast<uint16_t>(-100));
  EXPECT_DOUBLE_EQ(DecodeValue(Format(DataType::kInt, WordOrder::kABCD, 0.01), r), -1.0);
  EncodeValue(Format(DataType::kInt, WordOrder::kBADC), -2, r);  // 0xFFFE, bytes swapped
  EXPECT_EQ(r[0], 0xFEFF);
  EncodeValue(Format(DataType::kUint, WordOrder::kABCD, 1, 100), 150, r);  // raw = 50
  EXPECT_EQ(r[0], 50);
  EncodeValue(Format(DataType::kUdint), 70000, r);
  EXPECT_THAT(r, ElementsAre(1, 70000 - 65536));
  // Saturation at both ends of every integer type; NaN encodes as raw 0.
  EncodeValue(Format(DataType::kInt), 1e9, r);
  EXPECT_EQ(r[0], 0x7FFF);
  EncodeValue(Format(DataType::kInt), -1e9, r);
  EXPECT_EQ(r[0], 0x8000);
  EncodeValue(Format(DataType::kUint), -5, r);
  EXPECT_EQ(r[0], 0);
  EncodeValue(Format(DataType::kUint), 1e9, r);
  EXPECT_EQ(r[0], 0xFFFF);
  EncodeValue(Format(DataType::kDint), 1e12, r);
  EXPECT_THAT(r, ElementsAre(0x7FFF, 0xFFFF));
  EncodeValue(Format(DataType::kDint), -1e12, r);
  EXPECT_THAT(r, ElementsAre(0x8000, 0x0000));
  EncodeValue(Format(DataType::kUdint), -1, r);
  EXPECT_THAT(r, ElementsAre(0, 0));
  EncodeValue(Format(DataType::kUdint), 1e12, r);
  EXPECT_THAT(r, ElementsAre(0xFFFF, 0xFFFF));
  EncodeValue(Format(DataType::kInt), std::numeric_limits<double>::quiet_NaN(), r);
  EXPECT_EQ(r[0], 0);
  // Rounding to nearest, ties to even (std::nearbyint in the default rounding mode).
  EncodeValue(Format(DataType::kInt), 2.5, r);
  EXPECT_EQ(r[0], 2);
  EncodeValue(Format(DataType::kInt), -3.5, r);
  EXPECT_EQ(r[0], static_cast<uint16_t>(-4));
}

TEST(Registers, WidthsRangesAndNames) {
  EXPECT_EQ(TypeWidth(DataType::kBool), 1);
  EXPECT_EQ(TypeWidth(DataType::kInt), 1);
  EXPECT_EQ(TypeWidth(DataType::kUdint), 2);
  EXPECT_EQ(TypeWidth(DataType::kReal), 2);
  EXPECT_EQ(TypeWidth(DataType::kLreal), 4);
  EXPECT_EQ(RawRange(DataType::kInt), std::make_pair(-32768.0, 32767.0));
  EXPECT_EQ(RawRange(DataType::kUdint), std::make_pair(0.0, 4294967295.0));
  EXPECT_EQ(TypeName(DataType::kLreal), "LREAL");
  EXPECT_EQ(WordOrderName(WordOrder::kBADC), "BADC");
  EXPECT_EQ(TableName(Table::kDiscreteInput), "discrete_input");
}

TEST(Spec, QuantityLimitsPerTable) {
  EXPECT_TRUE(IsBitTable(Table::kCoil));
  EXPECT_FALSE(IsBitTable(Table::kInputRegister));
  EXPECT_TRUE(IsWritableTable(Table::kHoldingRegister));
  EXPECT_FALSE(IsWritableTable(Table::kDiscreteInput));
  EXPECT_EQ(MaxReadQuantity(Table::kDiscreteInput), 2000);
  EXPECT_EQ(MaxReadQuantity(Table::kInputRegister), 125);
  EXPECT_EQ(MaxWriteQuantity(Table::kCoil), 1968);
  EXPECT_EQ(MaxWriteQuantity(Table::kHoldingRegister), 123);
}

}  // namespace
}  // namespace hils::modbus
