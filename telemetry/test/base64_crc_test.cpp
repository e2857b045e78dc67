// The two encodings the viewers check byte for byte: PointCloud data (base64)
// and MCAP chunk / summary checksums (CRC-32).
#include <gtest/gtest.h>

#include "kestrel/telemetry/flight_encoder.hpp"
#include "kestrel/telemetry/mcap_writer.hpp"

using namespace kestrel::telemetry;

TEST(Encodings, Base64MatchesRfc4648Vectors) {
  EXPECT_EQ(base64("", 0), "");
  EXPECT_EQ(base64("f", 1), "Zg==");
  EXPECT_EQ(base64("fo", 2), "Zm8=");
  EXPECT_EQ(base64("foo", 3), "Zm9v");
  EXPECT_EQ(base64("foobar", 6), "Zm9vYmFy");
}

TEST(Encodings, Crc32MatchesTheCheckValueAndChains) {
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(crc32("6789", 4, crc32("12345", 5)), 0xCBF43926u);
}

TEST(Encodings, UnknownCompressionIsNamed) {
  EXPECT_EQ(parse_mcap_compression("lz4"), McapCompression::Lz4);
  try {
    parse_mcap_compression("gzip");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gzip"), std::string::npos);
  }
}
