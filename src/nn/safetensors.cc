#include "nn/safetensors.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <utility>

namespace fwuav {

static_assert(std::endian::native == std::endian::little,
              "safetensors data are little-endian; this code copies raw memory");

namespace {

constexpr std::uint64_t kMaxHeaderBytes = 100'000'000;  // as the reference implementation

struct DTypeInfo {
  DType dtype;
  const char* name;
  std::size_t size;
};
constexpr DTypeInfo kDTypes[] = {{DType::kF32, "F32", 4},
                                 {DType::kF64, "F64", 8},
                                 {DType::kI64, "I64", 8},
                                 {DType::kI32, "I32", 4},
                                 {DType::kU8, "U8", 1}};

const DTypeInfo& Info(DType dtype) {
  for (const DTypeInfo& info : kDTypes) {
    if (info.dtype == dtype) return info;
  }
  throw FormatError("unknown dtype enumerator");
}

template <typename T>
Tensor MakeTensor(DType dtype, std::vector<std::int64_t> shape, std::span<const T> values) {
  Tensor t;
  t.dtype = dtype;
  t.shape = std::move(shape);
  if (t.num_elements() != static_cast<std::int64_t>(values.size())) {
    throw FormatError("tensor of shape " + ShapeString(t.shape) + " given " +
                      std::to_string(values.size()) + " values");
  }
  t.data.resize(values.size_bytes());
  if (!values.empty()) std::memcpy(t.data.data(), values.data(), values.size_bytes());
  return t;
}

template <typename T>
std::vector<T> TensorValues(const Tensor& t, DType want) {
  if (t.dtype != want) {
    throw FormatError(std::string("tensor has dtype ") + DTypeName(t.dtype) + ", expected " +
                      DTypeName(want));
  }
  if (t.data.size() != static_cast<std::size_t>(t.num_elements()) * sizeof(T)) {
    throw FormatError("tensor byte size does not match its shape " + ShapeString(t.shape));
  }
  std::vector<T> out(t.data.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), t.data.data(), t.data.size());
  return out;
}

std::uint64_t ReadU64(const std::byte* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}

[[noreturn]] void Fail(const std::string& message) { throw FormatError("safetensors: " + message); }

}  // namespace

const char* DTypeName(DType dtype) { return Info(dtype).name; }
std::size_t DTypeSize(DType dtype) { return Info(dtype).size; }

std::int64_t Tensor::num_elements() const {
  std::int64_t n = 1;
  for (std::int64_t d : shape) {
    if (d < 0) throw FormatError("negative dimension in shape " + ShapeString(shape));
    if (d != 0 && n > std::numeric_limits<std::int64_t>::max() / d) {
      throw FormatError("shape " + ShapeString(shape) + " overflows");
    }
    n *= d;
  }
  return n;
}

Tensor Tensor::F32(std::vector<std::int64_t> shape, std::span<const float> values) {
  return MakeTensor(DType::kF32, std::move(shape), values);
}
Tensor Tensor::F64(std::vector<std::int64_t> shape, std::span<const double> values) {
  return MakeTensor(DType::kF64, std::move(shape), values);
}
Tensor Tensor::I64(std::vector<std::int64_t> shape, std::span<const std::int64_t> values) {
  return MakeTensor(DType::kI64, std::move(shape), values);
}
std::vector<float> Tensor::ToF32() const { return TensorValues<float>(*this, DType::kF32); }
std::vector<double> Tensor::ToF64() const { return TensorValues<double>(*this, DType::kF64); }
std::vector<std::int64_t> Tensor::ToI64() const {
  return TensorValues<std::int64_t>(*this, DType::kI64);
}

std::string ShapeString(std::span<const std::int64_t> shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(shape[i]);
  }
  return s + "]";
}

const Tensor& TensorMap::at(const std::string& name) const {
  auto it = tensors.find(name);
  if (it == tensors.end()) throw FormatError("missing tensor '" + name + "'");
  return it->second;
}

const std::string& TensorMap::meta(const std::string& key) const {
  auto it = metadata.find(key);
  if (it == metadata.end()) throw FormatError("missing metadata '" + key + "'");
  return it->second;
}

std::vector<std::byte> SerializeSafetensors(const TensorMap& tensors) {
  nlohmann::json header = nlohmann::json::object();
  std::uint64_t offset = 0;
  for (const auto& [name, t] : tensors.tensors) {
    if (name == "__metadata__") throw FormatError("tensor may not be named __metadata__");
    const std::uint64_t bytes = static_cast<std::uint64_t>(t.num_elements()) * DTypeSize(t.dtype);
    if (bytes != t.data.size()) {
      throw FormatError("tensor '" + name + "': " + std::to_string(t.data.size()) +
                        " bytes for shape " + ShapeString(t.shape) + " of " + DTypeName(t.dtype));
    }
    header[name] = {{"dtype", DTypeName(t.dtype)},
                    {"shape", t.shape},
                    {"data_offsets", {offset, offset + bytes}}};
    offset += bytes;
  }
  if (!tensors.metadata.empty()) header["__metadata__"] = tensors.metadata;
  std::string text = header.dump();
  text.append((8 - text.size() % 8) % 8, ' ');
  std::vector<std::byte> out(8 + text.size() + offset);
  const std::uint64_t n = text.size();
  std::memcpy(out.data(), &n, 8);
  std::memcpy(out.data() + 8, text.data(), text.size());
  std::byte* data = out.data() + 8 + text.size();
  for (const auto& [name, t] : tensors.tensors) {
    if (!t.data.empty()) std::memcpy(data, t.data.data(), t.data.size());
    data += t.data.size();
  }
  return out;
}

TensorMap ParseSafetensors(std::span<const std::byte> bytes) {
  if (bytes.size() < 8) Fail("file of " + std::to_string(bytes.size()) + " bytes has no header");
  const std::uint64_t header_len = ReadU64(bytes.data());
  if (header_len > kMaxHeaderBytes)
    Fail("header length " + std::to_string(header_len) + " too large");
  if (header_len > bytes.size() - 8) {
    Fail("header length " + std::to_string(header_len) + " exceeds the " +
         std::to_string(bytes.size() - 8) + " bytes after it");
  }
  if (header_len == 0 || static_cast<char>(bytes[8]) != '{') Fail("header is not a JSON object");
  const char* text = reinterpret_cast<const char*>(bytes.data() + 8);
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(text, text + header_len);
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    Fail("header JSON does not parse: " + what);
  }
  if (!header.is_object()) Fail("header is not a JSON object");

  const std::span<const std::byte> buffer = bytes.subspan(8 + header_len);
  TensorMap result;
  struct Span {
    std::uint64_t begin, end;
    const std::string* name;
  };
  std::vector<Span> spans;
  for (const auto& [name, entry] : header.items()) {
    if (name == "__metadata__") {
      if (!entry.is_object()) Fail("__metadata__ is not an object");
      for (const auto& [key, value] : entry.items()) {
        if (!value.is_string()) Fail("__metadata__ value of '" + key + "' is not a string");
        result.metadata[key] = value.get<std::string>();
      }
      continue;
    }
    const std::string where = "tensor '" + name + "': ";
    if (!entry.is_object()) Fail(where + "entry is not an object");
    for (const auto& [key, value] : entry.items()) {
      if (key != "dtype" && key != "shape" && key != "data_offsets") {
        Fail(where + "unknown field '" + key + "'");
      }
    }
    if (!entry.contains("dtype") || !entry["dtype"].is_string()) Fail(where + "dtype missing");
    if (!entry.contains("shape") || !entry["shape"].is_array()) Fail(where + "shape missing");
    if (!entry.contains("data_offsets") || !entry["data_offsets"].is_array() ||
        entry["data_offsets"].size() != 2) {
      Fail(where + "data_offsets must be [begin, end]");
    }
    Tensor t;
    const std::string dtype_name = entry["dtype"].get<std::string>();
    const DTypeInfo* info = nullptr;
    for (const DTypeInfo& candidate : kDTypes) {
      if (dtype_name == candidate.name) info = &candidate;
    }
    if (info == nullptr) Fail(where + "unsupported dtype '" + dtype_name + "'");
    t.dtype = info->dtype;
    // Element count, bounded by the buffer so that nothing overflows.
    std::uint64_t elements = 1;
    bool empty = false;
    for (const auto& dim : entry["shape"]) {
      if (!dim.is_number_unsigned()) Fail(where + "shape entries must be non-negative integers");
      const std::uint64_t d = dim.get<std::uint64_t>();
      if (d > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
        Fail(where + "dimension too large");
      }
      t.shape.push_back(static_cast<std::int64_t>(d));
      if (d == 0) empty = true;
      if (!empty) {
        if (elements > buffer.size() / d) Fail(where + "shape larger than the data buffer");
        elements *= d;
      }
    }
    if (empty) elements = 0;
    const auto& offsets = entry["data_offsets"];
    if (!offsets[0].is_number_unsigned() || !offsets[1].is_number_unsigned()) {
      Fail(where + "data_offsets must be non-negative integers");
    }
    const std::uint64_t begin = offsets[0].get<std::uint64_t>();
    const std::uint64_t end = offsets[1].get<std::uint64_t>();
    if (begin > end || end > buffer.size()) {
      Fail(where + "data_offsets [" + std::to_string(begin) + ", " + std::to_string(end) +
           "] outside the data buffer of " + std::to_string(buffer.size()) + " bytes");
    }
    if (end - begin != elements * info->size) {
      Fail(where + "byte span " + std::to_string(end - begin) + " != shape " +
           ShapeString(t.shape) + " x " + std::to_string(info->size) + " bytes");
    }
    t.data.assign(buffer.begin() + static_cast<std::ptrdiff_t>(begin),
                  buffer.begin() + static_cast<std::ptrdiff_t>(end));
    auto [it, inserted] = result.tensors.emplace(name, std::move(t));
    if (!inserted) Fail(where + "duplicate name");
    spans.push_back({begin, end, &it->first});
  }
  // The tensors must tile the buffer: sorted by offset, each starts where the previous ended.
  std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) {
    return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
  });
  std::uint64_t expected = 0;
  for (const Span& s : spans) {
    if (s.begin != expected) {
      Fail("tensor '" + *s.name + "' starts at byte " + std::to_string(s.begin) +
           (s.begin < expected ? ", overlapping the previous tensor" : ", leaving a gap") +
           " (expected " + std::to_string(expected) + ")");
    }
    expected = s.end;
  }
  if (expected != buffer.size()) {
    Fail("data buffer has " + std::to_string(buffer.size() - expected) +
         " trailing bytes not covered by any tensor");
  }
  return result;
}

void WriteSafetensors(const std::string& path, const TensorMap& tensors) {
  const std::vector<std::byte> bytes = SerializeSafetensors(tensors);
  const std::string tmp = path + ".tmp";
  auto io_error = [&](const std::string& what) {
    const std::string message = what + " '" + tmp + "': " + std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error(message);
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot create '" + tmp + "': " + std::strerror(errno));
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      io_error("cannot write");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    io_error("cannot fsync");
  }
  if (::close(fd) != 0) io_error("cannot close");
  if (::rename(tmp.c_str(), path.c_str()) != 0) io_error("cannot rename to '" + path + "' from");
  // Make the rename itself durable.
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

TensorMap ReadSafetensors(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open '" + path + "'");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw std::runtime_error("cannot read '" + path + "'");
  in.seekg(0, std::ios::beg);
  std::vector<std::byte> bytes(static_cast<std::size_t>(size));
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size)) {
    throw std::runtime_error("cannot read '" + path + "'");
  }
  try {
    return ParseSafetensors(bytes);
  } catch (const FormatError& e) {
    throw FormatError(path + ": " + e.what());
  }
}

}  // namespace fwuav
