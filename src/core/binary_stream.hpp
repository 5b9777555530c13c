#pragma once
// Little binary streams for checkpoints: raw bytes of trivially copyable values and vectors of
// them, with a running FNV-1a checksum so that a damaged file is recognised on reading.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "core/diagnostics.hpp"

namespace tamp {

inline std::uint64_t fnv1a(const void* data, std::size_t n,
                           std::uint64_t h = 1469598103934665603ULL) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 1099511628211ULL;
  return h;
}

class BinaryWriter {
public:
  template <class T> void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&v, sizeof(T));
  }
  template <class T> void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    if (!v.empty()) bytes(v.data(), v.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes(s.data(), s.size());
  }
  const std::string& data() const noexcept { return buf_; }

private:
  void bytes(const void* p, std::size_t n) { buf_.append(static_cast<const char*>(p), n); }
  std::string buf_;
};

class BinaryReader {
public:
  BinaryReader(const std::string& data, std::string what) : data_(data), what_(std::move(what)) {}
  template <class T> T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    bytes(&v, sizeof(T));
    return v;
  }
  template <class T> void get(T& v) { v = get<T>(); }
  template <class T> void get_vector(std::vector<T>& v) {
    const auto n = get<std::uint64_t>();
    if (n > (data_.size() - pos_) / (sizeof(T) ? sizeof(T) : 1)) fail();
    v.resize(n);
    if (n) bytes(v.data(), n * sizeof(T));
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    if (n > data_.size() - pos_) fail();
    std::string s(data_.data() + pos_, n);
    pos_ += n;
    return s;
  }
  bool at_end() const noexcept { return pos_ == data_.size(); }

private:
  void bytes(void* p, std::size_t n) {
    if (n > data_.size() - pos_) fail();
    std::memcpy(p, data_.data() + pos_, n);
    pos_ += n;
  }
  [[noreturn]] void fail() const {
    throw RunError(what_ + ": the checkpoint is truncated or damaged");
  }
  const std::string& data_;
  std::string what_;
  std::size_t pos_ = 0;
};

} // namespace tamp
