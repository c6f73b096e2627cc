// libFuzzer harness of the safetensors checkpoint reader (src/nn/safetensors.h).
//
// Input: the bytes of a .safetensors file, parsed straight from memory by ParseSafetensors
// (ReadSafetensors is that plus reading the file). libFuzzer hands over a heap buffer of exactly
// `size` bytes, so AddressSanitizer flags any read outside the input.
//
// Findings (abort):
//  - any exception other than FormatError out of ParseSafetensors;
//  - a FormatError message that is not one line (documented; FWUAV_FUZZ_KNOWN_ISSUES=1 turns
//    this check off);
//  - an accepted file whose tensors are inconsistent (byte size != elements x dtype size, the
//    typed getter of its own dtype failing), or that does not survive
//    SerializeSafetensors -> ParseSafetensors unchanged.
//
// Known issue (reported; tolerated with FWUAV_FUZZ_KNOWN_ISSUES=1): a tensor name or metadata key
// holding a newline makes a multi-line message.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "nn/safetensors.h"

namespace {

using fwuav::DType;
using fwuav::FormatError;
using fwuav::Tensor;
using fwuav::TensorMap;
using fwuav::fuzz::CheckMessage;
using fwuav::fuzz::Finding;
using fwuav::fuzz::UnexpectedException;

void CheckTensor(const std::string& name, const Tensor& t) {
  const std::string where = "tensor '" + name + "' ";
  const std::int64_t n = t.num_elements();
  if (n < 0 || t.data.size() != static_cast<std::size_t>(n) * fwuav::DTypeSize(t.dtype)) {
    Finding(where + "has " + std::to_string(t.data.size()) + " bytes for shape " +
            fwuav::ShapeString(t.shape) + " of " + fwuav::DTypeName(t.dtype));
  }
  switch (t.dtype) {
    case DType::kF32:
      if (t.ToF32().size() != static_cast<std::size_t>(n)) Finding(where + "ToF32 size");
      break;
    case DType::kF64:
      if (t.ToF64().size() != static_cast<std::size_t>(n)) Finding(where + "ToF64 size");
      break;
    case DType::kI64:
      if (t.ToI64().size() != static_cast<std::size_t>(n)) Finding(where + "ToI64 size");
      break;
    case DType::kI32:
    case DType::kU8:
      break;
  }
}

bool SameTensors(const TensorMap& a, const TensorMap& b) {
  if (a.metadata != b.metadata || a.tensors.size() != b.tensors.size()) return false;
  for (auto ia = a.tensors.begin(), ib = b.tensors.begin(); ia != a.tensors.end(); ++ia, ++ib) {
    if (ia->first != ib->first || ia->second.dtype != ib->second.dtype ||
        ia->second.shape != ib->second.shape || ia->second.data != ib->second.data) {
      return false;
    }
  }
  return true;
}

void CheckAccepted(const TensorMap& map) {
  for (const auto& [name, tensor] : map.tensors) CheckTensor(name, tensor);
  std::vector<std::byte> bytes;
  try {
    bytes = fwuav::SerializeSafetensors(map);
  } catch (const FormatError& e) {
    Finding(std::string("an accepted tensor set does not serialize: ") + e.what());
  }
  try {
    if (!SameTensors(map, fwuav::ParseSafetensors(bytes))) {
      Finding("SerializeSafetensors -> ParseSafetensors changed the tensors");
    }
  } catch (const FormatError& e) {
    Finding(std::string("SerializeSafetensors output does not parse: ") + e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  std::optional<TensorMap> map;
  try {
    map = fwuav::ParseSafetensors(bytes);
  } catch (const FormatError& e) {
    CheckMessage("ParseSafetensors", e.what(), "");
    return 0;
  } catch (const std::exception& e) {
    UnexpectedException("ParseSafetensors", e);
  }
  try {
    CheckAccepted(*map);
  } catch (const std::exception& e) {
    UnexpectedException("a check of an accepted checkpoint", e);
  }
  return 0;
}
