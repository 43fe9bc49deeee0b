#include "hndp/trainer/nn/checkpoint.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "hndp/fnv1a.h"
#include "hndp/io/error.h"
#include "hndp/trainer/atomic_file.h"

namespace hndp::trainer::nn {

namespace {

constexpr char kMagic[8] = {'H', 'N', 'D', 'P', 'C', 'K', 'P', 'T'};
constexpr uint32_t kVersion = 1;

// From the short basis version 1 was written with, so every checkpoint since loads.
uint64_t Checksum(const char* data, size_t n) { return Fnv1a64(data, n, kFnv1a64ShortBasis); }

template <typename T>
void Put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

void PutFloats(std::string& out, const std::vector<float>& v) {
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
}

struct Reader {
  const std::string& data;
  const std::string& path;
  size_t pos = 0;

  void Need(size_t n, const char* what) {
    if (data.size() - pos < n)
      throw hndp::InputError(path + ": truncated checkpoint (while reading " + what + ")");
  }
  template <typename T>
  T Get(const char* what) {
    Need(sizeof(T), what);
    T v;
    std::memcpy(&v, data.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  std::vector<float> Floats(uint64_t n, const char* what) {
    if (n > (data.size() - pos) / sizeof(float))
      throw hndp::InputError(path + ": truncated checkpoint (while reading " + what + ")");
    std::vector<float> v(n);
    std::memcpy(v.data(), data.data() + pos, n * sizeof(float));
    pos += n * sizeof(float);
    return v;
  }
};

}  // namespace

Checkpoint MakeCheckpoint(const Network<float>& network, const Adam* adam, nlohmann::json meta) {
  Checkpoint c;
  c.spec = network.spec();
  c.parameters = network.parameters();
  if (adam) {
    c.has_adam = true;
    c.adam_steps = adam->steps();
    c.adam_m = adam->first_moment();
    c.adam_v = adam->second_moment();
  }
  c.meta = std::move(meta);
  return c;
}

void SaveCheckpoint(const std::string& path, const Checkpoint& c) {
  const size_t n = c.parameters.size();
  if (c.has_adam && (c.adam_m.size() != n || c.adam_v.size() != n))
    throw hndp::Error(path + ": checkpoint optimiser state does not match the parameters");
  const std::string json = nlohmann::json{{"spec", c.spec}, {"meta", c.meta}}.dump();
  std::string out(kMagic, sizeof kMagic);
  Put(out, kVersion);
  Put(out, uint32_t(0));
  Put(out, uint64_t(json.size()));
  out += json;
  Put(out, uint64_t(n));
  PutFloats(out, c.parameters);
  Put(out, uint8_t(c.has_adam ? 1 : 0));
  if (c.has_adam) {
    Put(out, int64_t(c.adam_steps));
    PutFloats(out, c.adam_m);
    PutFloats(out, c.adam_v);
  }
  Put(out, Checksum(out.data(), out.size()));
  WriteFileAtomically(path, out);
}

Checkpoint LoadCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw hndp::InputError(path + ": cannot open checkpoint");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < sizeof kMagic || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    throw hndp::InputError(path + ": not an hndp checkpoint (bad magic)");
  if (data.size() < sizeof kMagic + 8 + sizeof(uint64_t))
    throw hndp::InputError(path + ": truncated checkpoint");
  uint64_t stored;
  std::memcpy(&stored, data.data() + data.size() - sizeof stored, sizeof stored);
  if (Checksum(data.data(), data.size() - sizeof stored) != stored)
    throw hndp::InputError(path + ": checkpoint checksum mismatch (corrupted or truncated)");
  Reader r{data, path, sizeof kMagic};
  const uint32_t version = r.Get<uint32_t>("version");
  if (version != kVersion)
    throw hndp::InputError(path + ": checkpoint version " + std::to_string(version) +
                           ", this trainer reads version " + std::to_string(kVersion));
  (void)r.Get<uint32_t>("reserved");
  const uint64_t json_bytes = r.Get<uint64_t>("json size");
  r.Need(json_bytes, "json");
  Checkpoint c;
  try {
    const nlohmann::json j = nlohmann::json::parse(data.substr(r.pos, json_bytes));
    c.spec = j.at("spec").get<NetworkSpec>();
    c.meta = j.at("meta");
  } catch (const std::exception& e) {
    throw hndp::InputError(path + ": checkpoint header: " + e.what());
  }
  r.pos += json_bytes;
  const uint64_t n = r.Get<uint64_t>("parameter count");
  c.parameters = r.Floats(n, "parameters");
  c.has_adam = r.Get<uint8_t>("optimiser flag") != 0;
  if (c.has_adam) {
    c.adam_steps = r.Get<int64_t>("optimiser steps");
    c.adam_m = r.Floats(n, "optimiser first moments");
    c.adam_v = r.Floats(n, "optimiser second moments");
  }
  if (r.pos + sizeof stored != data.size())
    throw hndp::InputError(path + ": trailing bytes after the checkpoint data");
  const int expected = Network<float>(c.spec).parameter_count();
  if (uint64_t(expected) != n)
    throw hndp::InputError(path + ": checkpoint holds " + std::to_string(n) +
                           " parameters, its network spec needs " + std::to_string(expected));
  return c;
}

Network<float> NetworkFromCheckpoint(const Checkpoint& c, Adam* adam) {
  Network<float> net(c.spec);
  if (c.parameters.size() != net.parameters().size())
    throw std::invalid_argument("checkpoint: parameter count does not match its spec");
  net.parameters() = c.parameters;
  if (adam) {
    if (!c.has_adam) throw std::invalid_argument("checkpoint: holds no optimiser state");
    adam->Restore(c.adam_steps, c.adam_m, c.adam_v);
  }
  return net;
}

}  // namespace hndp::trainer::nn
