#ifndef FWUAV_NN_SAFETENSORS_H_
#define FWUAV_NN_SAFETENSORS_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "util/errors.h"

namespace fwuav {

// A malformed, truncated or inconsistent safetensors file or tensor set; the message is one line
// naming what is wrong.
class FormatError : public InputError {
 public:
  using InputError::InputError;
};

enum class DType { kF32, kF64, kI64, kI32, kU8 };

// "F32", "F64", "I64", "I32", "U8".
const char* DTypeName(DType dtype);
std::size_t DTypeSize(DType dtype);

// One tensor: dtype, shape (row-major, C order, as numpy), raw little-endian bytes.
struct Tensor {
  DType dtype = DType::kF32;
  std::vector<std::int64_t> shape;
  std::vector<std::byte> data;

  std::int64_t num_elements() const;
  // Typed copies in and out; the typed getters throw FormatError on a dtype mismatch.
  static Tensor F32(std::vector<std::int64_t> shape, std::span<const float> values);
  static Tensor F64(std::vector<std::int64_t> shape, std::span<const double> values);
  static Tensor I64(std::vector<std::int64_t> shape, std::span<const std::int64_t> values);
  static Tensor ScalarI64(std::int64_t value) { return I64({}, std::span(&value, 1)); }
  std::vector<float> ToF32() const;
  std::vector<double> ToF64() const;
  std::vector<std::int64_t> ToI64() const;
};

// "[64, 64]".
std::string ShapeString(std::span<const std::int64_t> shape);

// The content of one safetensors file: named tensors and the "__metadata__" string map.
struct TensorMap {
  std::map<std::string, Tensor> tensors;
  std::map<std::string, std::string> metadata;

  // Throws FormatError naming the tensor if it is missing.
  const Tensor& at(const std::string& name) const;
  const std::string& meta(const std::string& key) const;
};

// The file format (https://github.com/huggingface/safetensors): 8-byte little-endian header
// length N, N bytes of JSON {name: {"dtype", "shape", "data_offsets": [begin, end]}, ...,
// "__metadata__": {string: string}} padded with spaces to a multiple of 8, then the data buffer;
// offsets are relative to the buffer, tensors tile it contiguously in name order.
std::vector<std::byte> SerializeSafetensors(const TensorMap& tensors);
// Validates everything (header length against the size, JSON, dtypes, shapes, offsets in range,
// non-overlapping and covering the buffer, shape x dtype size = byte span) and throws
// FormatError otherwise. Never reads outside `bytes`.
TensorMap ParseSafetensors(std::span<const std::byte> bytes);

// Writes atomically: `path + ".tmp"`, fsync, rename over `path`, fsync of the directory. Throws
// std::runtime_error on an I/O failure (the temporary file is removed).
void WriteSafetensors(const std::string& path, const TensorMap& tensors);
// Reads and parses a whole file; FormatError for bad content, std::runtime_error if unreadable.
TensorMap ReadSafetensors(const std::string& path);

}  // namespace fwuav

#endif  // FWUAV_NN_SAFETENSORS_H_
