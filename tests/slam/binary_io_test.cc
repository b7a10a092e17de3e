#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dropd/core/errors.h"
#include "dropd/slam/binary_reader.h"
#include "dropd/slam/binary_writer.h"
#include "dropd/slam/crc32.h"

namespace dropd::slam {
namespace {

using ::testing::HasSubstr;

TEST(Crc32Test, MatchesTheStandardCheckValueAndChains) {
  EXPECT_EQ(Crc32("123456789"), 0xCBF43926u);  // the CRC-32/ISO-HDLC check value
  EXPECT_EQ(Crc32(""), 0u);
  EXPECT_EQ(Crc32(std::string_view("56789"), Crc32("1234")), 0xCBF43926u);
}

TEST(BinaryIoTest, RoundTripsValuesAndStrings) {
  BinaryWriter out;
  out.Put(uint32_t{7});
  out.Put(-2.5);
  out.PutString("depth");
  Descriptor d;
  d.SetBit(3);
  d.SetBit(200);
  out.PutDescriptor(d);
  out.PutVec3(Vec3d(1, 2, 3));
  BinaryReader in(out.data(), "buffer");
  EXPECT_EQ(in.Get<uint32_t>(), 7u);
  EXPECT_EQ(in.Get<double>(), -2.5);
  EXPECT_EQ(in.GetString(16), "depth");
  EXPECT_EQ(in.GetDescriptor(), d);
  EXPECT_EQ(in.GetVec3(), Vec3d(1, 2, 3));
  EXPECT_EQ(in.remaining(), 0u);
}

TEST(BinaryIoTest, ReadingPastTheEndOrImplausibleCountsThrow) {
  BinaryWriter out;
  out.Put(uint64_t{1000});  // a count of 1000 elements followed by 8 bytes
  out.Put(uint64_t{0});
  {
    BinaryReader in(out.data(), "f.bin");
    try {
      in.GetCount(4, "point");
      ADD_FAILURE() << "accepted an implausible count";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("f.bin"));
      EXPECT_THAT(e.what(), HasSubstr("implausible point count 1000"));
    }
  }
  BinaryReader in(out.data(), "f.bin");
  EXPECT_EQ(in.Get<uint64_t>(), 1000u);
  EXPECT_EQ(in.Get<uint64_t>(), 0u);
  EXPECT_THROW(in.Get<uint8_t>(), InputError);
  BinaryWriter text;
  text.PutString("a long string");
  BinaryReader short_limit(text.data(), "t.bin");
  EXPECT_THROW(short_limit.GetString(4), InputError);
}

}  // namespace
}  // namespace dropd::slam
