// Appending text to a string through a raw cursor, and its digest as it is
// written, for the kernel printers (kernel_printer.cc, kernel_batch.cc) and
// the emitter (kernel.cc). Internal to derive/symbolic.
#pragma once

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include <bipedgen/derive/symbolic/prefault.h>

namespace bipedgen::symbolic::internal {

// Fnv1a64 (kernel.h) of a text from a given offset on, fed as the text grows.
// A Writer given one feeds it each line as the next begins: the hash is a
// chain of dependent multiplies (a few cycles a byte) that the processor then
// runs beside the printing of the next line, instead of after the whole text.
class RunningDigest {
 public:
  explicit RunningDigest(std::size_t from) : at_(from) {}
  // Hashes text[at, upto), where at is where the previous call stopped.
  void CatchUp(const char* text, std::size_t upto) {
    std::uint64_t h = h_;
    for (std::size_t i = at_; i < upto; ++i) {
      h ^= static_cast<unsigned char>(text[i]);
      h *= 0x100000001b3ULL;
    }
    h_ = h;
    at_ = std::max(at_, upto);
  }
  void CatchUp(const std::string& text) { CatchUp(text.data(), text.size()); }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
  std::size_t at_;
};

// Reserve(n) once per line, then unchecked writes. The string is grown ahead
// and cut to size by Finish.
class Writer {
 public:
  // digest, if given, is fed the string's text up to each line's start.
  explicit Writer(std::string& s, RunningDigest* digest = nullptr)
      : s_(s), p_(s.data() + s.size()), end_(p_), digest_(digest) {}
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer() { Finish(); }

  void Reserve(std::size_t n) {
    if (digest_) digest_->CatchUp(s_.data(), static_cast<std::size_t>(p_ - s_.data()));
    if (static_cast<std::size_t>(end_ - p_) >= n) return;
    // In steps of 16 KiB within the capacity (each page is zeroed just before
    // it is written), doubling past it.
    std::size_t pos = static_cast<std::size_t>(p_ - s_.data());
    std::size_t capacity = s_.capacity();
    std::size_t target = pos + n <= capacity ? std::min(capacity, pos + std::max<std::size_t>(n, 16384))
                                             : std::max(pos + n, 2 * capacity);
    s_.resize(target);
    p_ = s_.data() + pos;
    end_ = s_.data() + s_.size();
  }
  void Put(std::string_view v) {
    std::memcpy(p_, v.data(), v.size());
    p_ += v.size();
  }
  void Put(char c) { *p_++ = c; }
  void Int(std::uint64_t v) { p_ = std::to_chars(p_, end_, v).ptr; }
  void Finish() {
    if (s_.data() + s_.size() != p_) s_.resize(static_cast<std::size_t>(p_ - s_.data()));
    end_ = p_;
  }

 private:
  std::string& s_;
  char* p_;
  char* end_;
  RunningDigest* digest_;
};

// s.reserve(capacity) with the reserved pages mapped in at once: an emitted
// text (up to a few MiB) is written front to back right after.
inline void ReserveText(std::string& s, std::size_t capacity) {
  s.reserve(capacity);
  detail::PrefaultPages(s.data() + s.size(), s.capacity() - s.size());
}

// The decimal digits of v.
inline std::size_t Digits(std::uint64_t v) {
  std::size_t n = 1;
  for (; v >= 10; v /= 10) ++n;
  return n;
}

}  // namespace bipedgen::symbolic::internal
