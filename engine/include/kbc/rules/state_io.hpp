// The state of a run as bytes, for a checkpoint: an engine's, a controller's, a predictor's, a subsystem's.
// Values are written as their raw bytes (a double round-trips exactly), so a checkpoint is read back by the
// same build on the same kind of machine; the checkpoint file's header (the CLI's checkpoint.hpp) says which.
// One visit function per class serves both directions: `archive.field(x)` writes x to a StateWriter and
// reads it back from a StateReader. Neither is for the control step: both allocate.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace kbc {

// FNV-1a, 64 bits: the one hash of saved states and checkpoints (their payloads, keys and configurations).
// `hash` chains calls over several pieces.
inline constexpr std::uint64_t fnv1a_offset = 0xcbf29ce484222325ULL;
inline std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t hash = fnv1a_offset) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 0x100000001b3ULL;
  return hash;
}
inline std::uint64_t fnv1a(const std::string& text, std::uint64_t hash = fnv1a_offset) {
  return fnv1a(text.data(), text.size(), hash);
}

class StateWriter {
 public:
  static constexpr bool reading = false;
  template <class T>
  void field(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "a field is raw bytes, or a container of them");
    bytes(&value, sizeof value);
  }
  template <class T, class Allocator>
  void field(const std::vector<T, Allocator>& values) {
    size(values.size());
    if constexpr (std::is_trivially_copyable_v<T>) bytes(values.data(), values.size() * sizeof(T));
    else
      for (const T& v : values) field(v);
  }
  template <class T, std::size_t N>
  void field(const std::array<T, N>& values) {
    for (const T& v : values) field(v);
  }
  void field(const std::string& text) {
    size(text.size());
    bytes(text.data(), text.size());
  }
  template <class K, class V>
  void field(const std::map<K, V>& map) {
    size(map.size());
    for (const auto& [key, value] : map) {
      field(key);
      field(value);
    }
  }
  void size(std::size_t n) { field(static_cast<std::uint64_t>(n)); }
  void bytes(const void* data, std::size_t count) { out_.append(static_cast<const char*>(data), count); }
  // A part that cannot be saved (a host's predictor without save()): the writer remembers why.
  void fail(std::string why) {
    if (error_.empty()) error_ = std::move(why);
  }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& data() const { return out_; }

 private:
  std::string out_;
  std::string error_;
};

// Reads what a StateWriter wrote, in the same order. A read past the end, a size larger than what is left, or
// a value that does not fit the object it is read into (see fail()) makes ok() false; the values read after
// that are left as they were, and the object must then be thrown away.
class StateReader {
 public:
  static constexpr bool reading = true;
  StateReader(const char* data, std::size_t size) : at_(data), end_(data + size) {}
  template <class T>
  void field(T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "a field is raw bytes, or a container of them");
    bytes(&value, sizeof value);
  }
  template <class T, class Allocator>
  void field(std::vector<T, Allocator>& values) {
    const std::size_t n = size(sizeof(T) < 8 ? sizeof(T) : 8);
    if (!ok()) return;
    values.resize(n);  // never shrinks the capacity: what the object reserved stays reserved
    if constexpr (std::is_trivially_copyable_v<T>) bytes(values.data(), n * sizeof(T));
    else
      for (T& v : values) field(v);
  }
  template <class T, std::size_t N>
  void field(std::array<T, N>& values) {
    for (T& v : values) field(v);
  }
  void field(std::string& text) {
    const std::size_t n = size(1);
    if (!ok()) return;
    text.resize(n);
    bytes(text.data(), n);
  }
  template <class K, class V>
  void field(std::map<K, V>& map) {
    const std::size_t n = size(2);
    map.clear();
    for (std::size_t i = 0; i < n && ok(); ++i) {
      K key{};
      V value{};
      field(key);
      field(value);
      map[key] = value;
    }
  }
  // A count, refused when even `least` bytes per element would not fit in what is left.
  std::size_t size(std::size_t least) {
    std::uint64_t n = 0;
    field(n);
    if (ok() && least > 0 && n > static_cast<std::uint64_t>(end_ - at_) / least) fail("a count larger than the data");
    return ok() ? static_cast<std::size_t>(n) : 0;
  }
  void bytes(void* data, std::size_t count) {
    if (!ok()) return;
    if (count > static_cast<std::size_t>(end_ - at_)) return fail("the data ends early");
    if (count) std::memcpy(data, at_, count);
    at_ += count;
  }
  // The data does not fit what it is read into (another rule base, another plant): what is wrong.
  void fail(std::string why) {
    if (error_.empty()) error_ = std::move(why);
  }
  // A count read must be this one (the size of something the description fixes).
  void expect(std::size_t read, std::size_t wanted, const char* what) {
    if (ok() && read != wanted)
      fail(std::string(what) + " does not fit: " + std::to_string(read) + " read, " + std::to_string(wanted) +
           " expected");
  }
  bool ok() const { return error_.empty(); }
  bool at_end() const { return at_ == end_; }
  const std::string& error() const { return error_; }

 private:
  const char* at_;
  const char* end_;
  std::string error_;
};

}  // namespace kbc
