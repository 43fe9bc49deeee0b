// Little-endian byte records with a trailing FNV-1a 64 checksum, for the
// learner and collector states (ppo_agent.h, rollout.h). Private header.
#ifndef HNDP_RL_LEARN_PPO_STATE_BYTES_H_
#define HNDP_RL_LEARN_PPO_STATE_BYTES_H_

#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "hndp/fnv1a.h"

namespace hndp::rl::detail {

static_assert(std::endian::native == std::endian::little,
              "state bytes assume a little-endian host");

class ByteWriter {
 public:
  explicit ByteWriter(const char magic[8]) { out_.append(magic, 8); }
  template <typename T>
  void Put(T v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <typename T>
  void PutArray(const std::vector<T>& v) {
    Put<uint64_t>(v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void PutBytes(const std::string& bytes) {
    Put<uint64_t>(bytes.size());
    out_.append(bytes);
  }
  std::string Finish() {
    Put<uint64_t>(Fnv1a64(out_.data(), out_.size()));
    return std::move(out_);
  }

 private:
  std::string out_;
};

class ByteReader {
 public:
  // Checks the magic and the checksum; `what` names the record in errors.
  ByteReader(const std::string& bytes, const char magic[8], std::string what)
      : bytes_(bytes), what_(std::move(what)) {
    if (bytes.size() < 16 || std::memcmp(bytes.data(), magic, 8) != 0)
      Fail("bad magic (not this kind of record)");
    uint64_t sum;
    std::memcpy(&sum, bytes.data() + bytes.size() - 8, 8);
    if (sum != Fnv1a64(bytes.data(), bytes.size() - 8)) Fail("checksum mismatch (corrupted)");
    pos_ = 8;
    end_ = bytes.size() - 8;
  }
  template <typename T>
  T Get() {
    if (end_ - pos_ < sizeof(T)) Fail("truncated");
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  // An array whose length must be `expected` (named `field` in the error).
  template <typename T>
  std::vector<T> GetArray(size_t expected, const char* field) {
    const uint64_t n = Get<uint64_t>();
    if (n != expected)
      Fail(std::string(field) + " holds " + std::to_string(n) + " values, expected " +
           std::to_string(expected));
    if ((end_ - pos_) / sizeof(T) < n) Fail("truncated");
    std::vector<T> v(n);
    std::memcpy(v.data(), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  std::string GetBytes() {
    const uint64_t n = Get<uint64_t>();
    if (end_ - pos_ < n) Fail("truncated");
    std::string v = bytes_.substr(pos_, n);
    pos_ += n;
    return v;
  }
  void ExpectEnd() {
    if (pos_ != end_) Fail("trailing bytes");
  }
  [[noreturn]] void Fail(const std::string& why) const {
    throw std::runtime_error(what_ + ": " + why);
  }

 private:
  const std::string& bytes_;
  std::string what_;
  size_t pos_ = 0, end_ = 0;
};

}  // namespace hndp::rl::detail

#endif  // HNDP_RL_LEARN_PPO_STATE_BYTES_H_
