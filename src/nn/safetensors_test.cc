#include "nn/safetensors.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

namespace fwuav {
namespace {

TensorMap Sample() {
  TensorMap m;
  const std::vector<float> w = {1.5f, -2.0f, 3.25f, 0.0f, 1e-30f, -7.0f};
  m.tensors["a.weight"] = Tensor::F32({2, 3}, w);
  const std::vector<double> d = {3.141592653589793, -1e300};
  m.tensors["b.f64"] = Tensor::F64({2}, d);
  m.tensors["c.step"] = Tensor::ScalarI64(-1234567890123);
  m.tensors["d.empty"] = Tensor::F32({0, 4}, std::vector<float>{});
  m.metadata["rng"] = "1 2 3";
  m.metadata["note"] = "ünïcode \"quoted\"";
  return m;
}

// A file with the given header text and `data_bytes` zero bytes of data.
std::vector<std::byte> FileWithHeader(const std::string& header, std::size_t data_bytes) {
  std::vector<std::byte> out(8 + header.size() + data_bytes);
  const std::uint64_t n = header.size();
  std::memcpy(out.data(), &n, 8);
  std::memcpy(out.data() + 8, header.data(), header.size());
  return out;
}

TEST(Safetensors, RoundTripsInMemoryAndOnDisk) {
  const TensorMap m = Sample();
  const std::vector<std::byte> bytes = SerializeSafetensors(m);
  // Layout: 8-byte length, header padded to 8 bytes, data 24 + 16 + 8 + 0 bytes.
  std::uint64_t n;
  std::memcpy(&n, bytes.data(), 8);
  EXPECT_EQ(n % 8, 0u);
  EXPECT_EQ(bytes.size(), 8 + n + 48);
  const auto header = nlohmann::json::parse(reinterpret_cast<const char*>(bytes.data()) + 8,
                                            reinterpret_cast<const char*>(bytes.data()) + 8 + n);
  EXPECT_EQ(header["a.weight"]["dtype"], "F32");
  EXPECT_EQ(header["a.weight"]["shape"], nlohmann::json({2, 3}));
  EXPECT_EQ(header["a.weight"]["data_offsets"], nlohmann::json({0, 24}));
  EXPECT_EQ(header["c.step"]["shape"], nlohmann::json::array());
  EXPECT_EQ(header["__metadata__"]["rng"], "1 2 3");

  for (const TensorMap& back :
       {ParseSafetensors(bytes), [&] {
          const std::string path =
              (std::filesystem::temp_directory_path() / "fwuav_nn_st_test.safetensors").string();
          WriteSafetensors(path, m);
          EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
          TensorMap t = ReadSafetensors(path);
          std::filesystem::remove(path);
          return t;
        }()}) {
    EXPECT_EQ(back.metadata, m.metadata);
    ASSERT_EQ(back.tensors.size(), m.tensors.size());
    for (const auto& [name, t] : m.tensors) {
      const Tensor& u = back.at(name);
      EXPECT_EQ(u.dtype, t.dtype) << name;
      EXPECT_EQ(u.shape, t.shape) << name;
      EXPECT_EQ(u.data, t.data) << name;
    }
    EXPECT_EQ(back.at("c.step").ToI64(), std::vector<std::int64_t>{-1234567890123});
    EXPECT_EQ(back.at("b.f64").ToF64()[0], 3.141592653589793);
  }
}

TEST(Safetensors, EveryTruncationRaisesFormatError) {
  const std::vector<std::byte> bytes = SerializeSafetensors(Sample());
  for (std::size_t len = 0; len < bytes.size(); ++len) {
    EXPECT_THROW(ParseSafetensors(std::span(bytes.data(), len)), FormatError) << len;
  }
}

TEST(Safetensors, CorruptedHeadersRaiseFormatError) {
  const char* bad_headers[] = {
      "",                                                                         // empty
      "[1, 2]",                                                                   // not an object
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [2], \"data_offsets\": [0, 8]",    // bad JSON
      "{\"a\": {\"dtype\": \"Q7\", \"shape\": [2], \"data_offsets\": [0, 8]}}",   // dtype
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [3], \"data_offsets\": [0, 8]}}",  // shape x size
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [-2], \"data_offsets\": [0, 8]}}",
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [2.0], \"data_offsets\": [0, 8]}}",
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [2], \"data_offsets\": [0, 9]}}",  // past the end
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [2], \"data_offsets\": [8, 0]}}",  // reversed
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [2], \"data_offsets\": [0]}}",
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [2]}}",                            // no offsets
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [1], \"data_offsets\": [0, 4]}}",  // trailing gap
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [2], \"data_offsets\": [0, 8]},"
      " \"b\": {\"dtype\": \"F32\", \"shape\": [1], \"data_offsets\": [4, 8]}}",  // overlap
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [1], \"data_offsets\": [4, 8]}}",  // leading gap
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [2], \"data_offsets\": [0, 8], \"x\": 1}}",
      "{\"__metadata__\": {\"k\": 5}, \"a\": {\"dtype\": \"F32\", \"shape\": [2], "
      "\"data_offsets\": [0, 8]}}",
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [4294967296, 4294967296, 4294967296], "
      "\"data_offsets\": [0, 8]}}",  // overflowing shape
      "{\"a\": \"\xff\xfe\"}",       // invalid UTF-8
  };
  for (const char* header : bad_headers) {
    EXPECT_THROW(ParseSafetensors(FileWithHeader(header, 8)), FormatError) << header;
  }
  // A header length larger than the file, and an absurd one.
  std::vector<std::byte> bytes = SerializeSafetensors(Sample());
  for (std::uint64_t n : {std::uint64_t{bytes.size()}, ~std::uint64_t{0}}) {
    std::memcpy(bytes.data(), &n, 8);
    EXPECT_THROW(ParseSafetensors(bytes), FormatError);
  }
  // The messages are one line.
  try {
    ParseSafetensors(FileWithHeader(bad_headers[2], 8));
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

// Random byte corruption of a valid file: parsing either succeeds or throws FormatError; never
// another exception, a crash, or an over-read (run under the asan preset to see the latter).
TEST(Safetensors, RandomCorruptionOnlyEverRaisesFormatError) {
  const std::vector<std::byte> good = SerializeSafetensors(Sample());
  std::mt19937_64 rng(99);
  int failures = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<std::byte> bytes = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int f = 0; f < flips; ++f) {
      bytes[rng() % bytes.size()] = static_cast<std::byte>(rng() & 0xff);
    }
    try {
      ParseSafetensors(bytes);
    } catch (const FormatError&) {
      ++failures;
    }
  }
  EXPECT_GT(failures, 100);
}

TEST(Safetensors, TypedAccessorsCheckDtypeAndMissingNames) {
  const TensorMap m = Sample();
  EXPECT_THROW(m.at("a.weight").ToF64(), FormatError);
  EXPECT_THROW(m.at("nope"), FormatError);
  EXPECT_THROW(m.meta("nope"), FormatError);
  EXPECT_THROW(Tensor::F32({2, 2}, std::vector<float>(3)), FormatError);
  EXPECT_THROW(ReadSafetensors("/nonexistent/dir/x.safetensors"), std::runtime_error);
}

TEST(Safetensors, WriteFailureLeavesNoFile) {
  EXPECT_THROW(WriteSafetensors("/nonexistent/dir/x.safetensors", Sample()), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists("/nonexistent/dir/x.safetensors.tmp"));
}

}  // namespace
}  // namespace fwuav
