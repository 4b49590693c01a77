// Small text formatter without printf or heap: integers, hex and fixed-point
// decimals into a fixed-capacity buffer. Shared by the firmware and the host
// build of the same loop so that both print byte-identical formats.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ztrack_fw {

/// Fixed-capacity, always NUL-terminated text; appending past the end truncates
/// and sets truncated().
template <std::size_t N>
class TextBuffer {
 public:
  static_assert(N >= 2, "TextBuffer needs room for one character and the NUL");

  /// Appends a NUL-terminated string.
  TextBuffer& str(const char* s) {
    while (s != nullptr && *s != '\0') ch(*s++);
    return *this;
  }
  /// Appends one character.
  TextBuffer& ch(char c) {
    if (len_ + 1 < N) {
      buf_[len_++] = c;
      buf_[len_] = '\0';
    } else {
      truncated_ = true;
    }
    return *this;
  }
  /// Appends a signed decimal integer.
  TextBuffer& i64(std::int64_t v) {
    if (v < 0) {
      ch('-');
      // Negate in unsigned arithmetic: defined for INT64_MIN too.
      return u64(~static_cast<std::uint64_t>(v) + 1u);
    }
    return u64(static_cast<std::uint64_t>(v));
  }
  /// Appends an unsigned decimal integer.
  TextBuffer& u64(std::uint64_t v) {
    char digits[20];
    int n = 0;
    do {
      digits[n++] = static_cast<char>('0' + static_cast<int>(v % 10u));
      v /= 10u;
    } while (v != 0u && n < 20);
    while (n > 0) ch(digits[--n]);
    return *this;
  }
  /// Appends 0x and `width` (clamped to 1..8) hexadecimal digits of v.
  TextBuffer& hex32(std::uint32_t v, int width = 8) {
    if (width < 1) width = 1;
    if (width > 8) width = 8;  // a shift by 32 or more would be undefined
    str("0x");
    for (int i = width - 1; i >= 0; --i) {
      const std::uint32_t nib = (v >> (4 * i)) & 0xFu;
      ch(static_cast<char>(nib < 10u ? '0' + static_cast<int>(nib) : 'a' + static_cast<int>(nib - 10u)));
    }
    return *this;
  }
  /// Appends v rounded to `decimals` (0..9) places, e.g. -0.001234; "nan", "inf"/"-inf" if
  /// not finite and "ovf"/"-ovf" if |v| >= 4e9 (no float printf: 32-bit integer arithmetic
  /// on the integer part and the scaled fraction, so no 64-bit float conversion is linked).
  template <class S>
  TextBuffer& fixed(S v, int decimals) {
    if (v != v) return str("nan");
    if (decimals < 0) decimals = 0;
    if (decimals > 9) decimals = 9;
    const bool neg = v < S(0);
    S a = neg ? -v : v;
    if (a >= S(4e9)) {
      const bool inf = !(a - a == S(0));  // inf - inf is NaN
      return str(inf ? (neg ? "-inf" : "inf") : (neg ? "-ovf" : "ovf"));
    }
    std::uint32_t scale = 1u;
    for (int i = 0; i < decimals; ++i) scale *= 10u;
    // Integer part first, then the fraction scaled and rounded, carrying into the
    // integer part when the fraction rounds up to 1.
    const std::uint32_t ip = static_cast<std::uint32_t>(a);
    const S frac = a - static_cast<S>(ip);
    std::uint32_t fp = static_cast<std::uint32_t>(frac * static_cast<S>(scale) + S(0.5));
    std::uint64_t ipr = ip;
    if (fp >= scale) {
      fp -= scale;
      ipr += 1u;
    }
    if (neg && (ipr != 0u || fp != 0u)) ch('-');
    u64(ipr);
    if (decimals > 0) {
      ch('.');
      char digits[9];
      for (int i = decimals - 1; i >= 0; --i) {
        digits[i] = static_cast<char>('0' + static_cast<int>(fp % 10u));
        fp /= 10u;
      }
      for (int i = 0; i < decimals; ++i) ch(digits[i]);
    }
    return *this;
  }
  /// Removes everything.
  void clear() {
    len_ = 0;
    buf_[0] = '\0';
    truncated_ = false;
  }
  const char* c_str() const { return buf_; }
  std::size_t size() const { return len_; }
  bool truncated() const { return truncated_; }

 private:
  char buf_[N] = {};
  std::size_t len_{0};
  bool truncated_{false};
};

/// "key=value\n" lines through sink(const char* line), one TextBuffer reused (no printf; the same
/// text on the MCU and the host, compared by platform/cortex-m/compare_figures.py).
template <class Sink>
class KeyValueLines {
 public:
  explicit KeyValueLines(Sink& sink) : sink_(sink) {}
  /// key=text
  void text(const char* key, const char* v) { emit(begin(key).str(v)); }
  /// key=integer
  void integer(const char* key, std::int64_t v) { emit(begin(key).i64(v)); }
  /// key=value with 6 decimals
  template <class S>
  void decimal(const char* key, S v) { emit(begin(key).fixed(v, 6)); }

 private:
  TextBuffer<96>& begin(const char* key) {
    t_.clear();
    return t_.str(key).ch('=');
  }
  void emit(TextBuffer<96>& t) { sink_(t.ch('\n').c_str()); }
  Sink& sink_;
  TextBuffer<96> t_{};
};

}  // namespace ztrack_fw
