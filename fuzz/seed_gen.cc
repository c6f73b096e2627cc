// Writes the generated part of the seed corpus: config/ (TOML from ConfigToToml, JSON from
// ConfigToJson, and near-misses) and checkpoint/ (safetensors files from SerializeSafetensors,
// and near-misses). The scenario seeds are hand-written files. Usage: fuzz_seed_gen CORPUS_DIR
// (normally fuzz/corpus). Every seed stays well below 20 KB.

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "config/config.h"
#include "nn/safetensors.h"

namespace {

namespace fs = std::filesystem;
using fwuav::Config;
using fwuav::DType;
using fwuav::Tensor;
using fwuav::TensorMap;

void WriteBytes(const fs::path& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::cerr << "cannot write " << path << "\n";
    std::exit(1);
  }
  if (size > 20 * 1024) {
    std::cerr << path << " is larger than 20 KB\n";
    std::exit(1);
  }
}

void WriteText(const fs::path& path, const std::string& text) {
  WriteBytes(path, text.data(), text.size());
}

void WriteMap(const fs::path& path, const TensorMap& map) {
  const std::vector<std::byte> bytes = fwuav::SerializeSafetensors(map);
  WriteBytes(path, bytes.data(), bytes.size());
}

void ConfigSeeds(const fs::path& dir) {
  fs::create_directories(dir);
  const Config defaults;
  WriteText(dir / "default.toml", fwuav::ConfigToToml(defaults));
  WriteText(dir / "default.json", fwuav::ConfigToJson(defaults).dump(2) + "\n");

  Config small = fwuav::LoadConfig(
      std::nullopt, {"flight.steps=20", "flight.radius_min_m=60.5", "channel.bandwidth_hz=1e6",
                     "ddqn.trunk_layers=[32, 32]", "ddqn.value_layers=16",
                     "ddqn.advantage_layers=16,8", "ddqn.loss=huber", "ddqn.decision_order=fixed",
                     "ddqn.communication=false", "ddqn.batch_size=8", "ddqn.warmup_transitions=16",
                     "ddqn.replay_capacity=1000", "trial.neighbours=2"});
  WriteText(dir / "small.toml", fwuav::ConfigToToml(small));
  WriteText(dir / "small.json", fwuav::ConfigToJson(small).dump() + "\n");

  // Hand-written documents, with and without overrides after the "\n---\n" separator.
  WriteText(dir / "sparse.toml",
            "[flight]\nsteps = 10\ntimestep_s = 1.5\n\n[ddqn]\ntrunk_layers = [64, 64]\n"
            "loss = \"mse\"\nepsilon_decay = 0.999\n");
  WriteText(dir / "empty_with_overrides.txt",
            "\n---\nflight.steps=5\nchannel.pathloss_exponent = 2.5\nddqn.trunk_layers=8,8\n"
            "ddqn.shared_parameters=true\n");
  WriteText(dir / "toml_with_overrides.txt",
            "[channel]\ntx_power_w = 0.5\nnear_field_loss_db = -38.0\n"
            "[hover]\nrotors = 6\n---\nhover.mass_kg=+2.5\nflight.height_max_m=1e3\n");
  WriteText(dir / "inline_tables.toml",
            "trial = { neighbours = 3, max_redraws = 10 }\nflight.steps = 7\n"
            "\"ddqn\".\"learning_rate\" = 5e-4\n");
  WriteText(dir / "json_with_overrides.txt",
            "{\"flight\": {\"steps\": 12, \"radius_max_m\": 800}, \"ddqn\": {\"loss\": \"huber\", "
            "\"trunk_layers\": [16]}}\n---\nflight.steps=13\n");

  // Near-misses: each is rejected for one reason.
  WriteText(dir / "miss_unknown_key.toml", "[channel]\nbandwith_hz = 2e7\n");
  WriteText(dir / "miss_unknown_section.toml", "[flite]\nsteps = 10\n");
  WriteText(dir / "miss_wrong_type.toml", "[channel]\npathloss_exponent = \"abc\"\n");
  WriteText(dir / "miss_int_float.toml", "[flight]\nsteps = 2.5\n");
  WriteText(dir / "miss_out_of_range.toml", "[ddqn]\ndiscount = 1.5\n");
  WriteText(dir / "miss_cross_key.toml", "[flight]\nradius_min_m = 500.0\nradius_max_m = 400.0\n");
  WriteText(dir / "miss_replay.toml",
            "[ddqn]\nreplay_capacity = 10000000\nstate_stack = 64\n[trial]\nneighbours = 64\n");
  WriteText(dir / "miss_nan.toml", "[channel]\nbandwidth_hz = nan\n");
  WriteText(dir / "miss_syntax.toml", "[flight\nsteps = = 3\n");
  WriteText(dir / "miss_section_value.toml", "flight = 3\n");
  WriteText(dir / "miss_big_int.toml", "[flight]\nsteps = 9223372036854775807\n");
  WriteText(dir / "miss_layers.toml", "[ddqn]\ntrunk_layers = [64, \"x\", 2048]\n");
  WriteText(dir / "miss_override.txt", "\n---\nflight.steps\n=3\nddqn.trunk_layers=[1,,2]\n");
  WriteText(dir / "miss_json.json", "{\"flight\": {\"steps\": -1.5}, \"seed\": 3}\n");
  WriteText(dir / "miss_json_type.json", "[{\"flight\": {}}, 18446744073709551615]\n");
}

Tensor Raw(DType dtype, std::vector<std::int64_t> shape, std::size_t bytes, std::uint8_t fill) {
  Tensor t;
  t.dtype = dtype;
  t.shape = std::move(shape);
  t.data.assign(bytes, std::byte{fill});
  return t;
}

std::vector<float> Ramp(std::size_t n, float scale) {
  std::vector<float> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = scale * static_cast<float>(i) - 1.0f;
  return v;
}

void CheckpointSeeds(const fs::path& dir) {
  fs::create_directories(dir);

  // The layout of a learner checkpoint (src/nn/dqn_learner.cc), at toy sizes.
  TensorMap learner;
  const int in = 8, hidden = 4, actions = 5, capacity = 3;
  learner.tensors["agent0.online.trunk.0.weight"] =
      Tensor::F32({hidden, in}, Ramp(static_cast<std::size_t>(hidden * in), 0.01f));
  learner.tensors["agent0.online.trunk.0.bias"] = Tensor::F32({hidden}, Ramp(hidden, 0.1f));
  learner.tensors["agent0.online.value.0.weight"] = Tensor::F32({1, hidden}, Ramp(hidden, 0.2f));
  learner.tensors["agent0.online.value.0.bias"] = Tensor::F32({1}, Ramp(1, 0.0f));
  learner.tensors["agent0.online.advantage.0.weight"] =
      Tensor::F32({actions, hidden}, Ramp(static_cast<std::size_t>(actions * hidden), 0.05f));
  learner.tensors["agent0.online.advantage.0.bias"] = Tensor::F32({actions}, Ramp(actions, 0.3f));
  learner.tensors["agent0.adam.step"] = Tensor::ScalarI64(17);
  learner.tensors["agent0.replay.state"] =
      Tensor::F32({capacity, in}, Ramp(static_cast<std::size_t>(capacity * in), 0.5f));
  const std::vector<std::int64_t> acts = {0, 4, 2};
  learner.tensors["agent0.replay.action"] = Tensor::I64({capacity}, acts);
  learner.tensors["agent0.replay.reward"] = Tensor::F32({capacity}, Ramp(capacity, 1.5f));
  learner.tensors["agent0.replay.size"] = Tensor::ScalarI64(3);
  learner.tensors["agent0.gradient_steps"] = Tensor::ScalarI64(9);
  learner.metadata["agent0.rng"] = "12345 67890";
  learner.metadata["agent0.config"] = "{\"trunk_layers\":[4],\"loss\":\"huber\"}";
  learner.metadata["format"] = "fwuav-ddqn-1";
  WriteMap(dir / "learner.safetensors", learner);

  TensorMap mixed;
  const std::vector<double> d = {0.5, -2.25, 1e300};
  mixed.tensors["a.weight"] = Tensor::F32({2, 3}, Ramp(6, 0.25f));
  mixed.tensors["b.f64"] = Tensor::F64({3}, d);
  mixed.tensors["c.step"] = Tensor::ScalarI64(-1234567890123);
  mixed.tensors["d.empty"] = Tensor::F32({0, 4}, std::vector<float>{});
  mixed.tensors["e.i32"] = Raw(DType::kI32, {2, 2}, 16, 0x7f);
  mixed.tensors["f.u8"] = Raw(DType::kU8, {5}, 5, 0xab);
  mixed.metadata["note"] =
      "\xc3\xbc"
      "n\xc3\xaf"
      "code \"quoted\"";
  WriteMap(dir / "mixed.safetensors", mixed);

  TensorMap only_metadata;
  only_metadata.metadata["k"] = "v";
  WriteMap(dir / "metadata_only.safetensors", only_metadata);
  WriteMap(dir / "empty.safetensors", TensorMap{});

  TensorMap one;
  one.tensors["x"] = Tensor::F32({1}, std::vector<float>{3.0f});
  WriteMap(dir / "one_scalar.safetensors", one);

  // Near-misses derived from a valid file.
  std::vector<std::byte> bytes = fwuav::SerializeSafetensors(mixed);
  WriteBytes(dir / "miss_truncated.safetensors", bytes.data(), bytes.size() - 3);
  std::vector<std::byte> longer = bytes;
  longer.push_back(std::byte{0});
  WriteBytes(dir / "miss_trailing.safetensors", longer.data(), longer.size());
  std::vector<std::byte> big_header = bytes;
  const std::uint64_t n = 1u << 20;
  std::memcpy(big_header.data(), &n, 8);
  WriteBytes(dir / "miss_header_length.safetensors", big_header.data(), big_header.size());

  const auto handmade = [&](const char* file, const std::string& header, std::size_t data_bytes) {
    std::string text = header;
    text.append((8 - text.size() % 8) % 8, ' ');
    std::vector<std::byte> out(8 + text.size() + data_bytes, std::byte{0x11});
    const std::uint64_t len = text.size();
    std::memcpy(out.data(), &len, 8);
    std::memcpy(out.data() + 8, text.data(), text.size());
    WriteBytes(dir / file, out.data(), out.size());
  };
  handmade("miss_overlap.safetensors",
           R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
           R"("b":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})",
           8);
  handmade("miss_gap.safetensors",
           R"({"a":{"dtype":"U8","shape":[2],"data_offsets":[0,2]},)"
           R"("b":{"dtype":"U8","shape":[2],"data_offsets":[3,5]}})",
           5);
  handmade("miss_shape_overflow.safetensors",
           R"({"a":{"dtype":"F64","shape":[4294967296,4294967296,16],"data_offsets":[0,8]}})", 8);
  handmade("miss_dtype.safetensors", R"({"a":{"dtype":"BF16","shape":[2],"data_offsets":[0,4]}})",
           4);
  handmade("miss_negative.safetensors",
           R"({"a":{"dtype":"I64","shape":[-1],"data_offsets":[0,8]}})", 8);
  handmade("miss_offsets.safetensors",
           R"({"a":{"dtype":"I32","shape":[1],"data_offsets":[8,4]},"__metadata__":{"x":1}})", 8);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seed_gen CORPUS_DIR\n";
    return 2;
  }
  const fs::path corpus = argv[1];
  ConfigSeeds(corpus / "config");
  CheckpointSeeds(corpus / "checkpoint");
  std::cout << "seeds written under " << corpus << "\n";
  return 0;
}
