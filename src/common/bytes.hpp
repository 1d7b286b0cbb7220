// Values packed into one byte string and read back in the same order: what a distributed run
// sends as one message (a rank's region, the obstacles' outline: docs/distributed.md). For
// trivially copyable values, their vectors, strings and vectors of strings; the reader trusts
// the writer (the same program on every rank).
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace granfv {

// (Counting: the bytes' length only, to reserve them before a second pass: a message of tens of
// megabytes built by appending costs its copies)
class ByteWriter {
 public:
  ByteWriter() : out_(own_) {}
  // into out (emptied; its memory kept: a buffer used again costs no fresh pages), or only counting
  explicit ByteWriter(std::string& out) : out_(out) { out_.clear(); }
  struct Counting {};
  explicit ByteWriter(Counting) : counting_(true), out_(own_) {}
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void put(const T& x) {
    append(reinterpret_cast<const char*>(&x), sizeof x);
  }
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void put(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    append(s.data(), s.size());
  }
  void put(const std::vector<std::string>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const auto& s : v) put(s);
  }
  std::string& bytes() { return out_; }
  std::size_t length() const { return counting_ ? counted_ : out_.size(); }

 private:
  void append(const char* data, std::size_t n) {
    if (counting_) counted_ += n;
    else out_.append(data, n);
  }
  bool counting_ = false;
  std::size_t counted_ = 0;
  std::string own_;
  std::string& out_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::string& in) : in_(in) {}
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void get(T& x) {
    std::memcpy(&x, in_.data() + at_, sizeof x);
    at_ += sizeof x;
  }
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void get(std::vector<T>& v) {
    v.resize(count());
    std::memcpy(v.data(), in_.data() + at_, v.size() * sizeof(T));
    at_ += v.size() * sizeof(T);
  }
  void get(std::string& s) {
    const std::size_t n = count();
    s.assign(in_, at_, n);
    at_ += n;
  }
  void get(std::vector<std::string>& v) {
    v.resize(count());
    for (auto& s : v) get(s);
  }

 private:
  std::size_t count() {
    std::uint64_t n = 0;
    get(n);
    return static_cast<std::size_t>(n);
  }
  const std::string& in_;
  std::size_t at_ = 0;
};

}  // namespace granfv
