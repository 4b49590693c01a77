// Table-driven CAN signal codec: Intel (little-endian) byte order, signed or
// unsigned raw integers, physical = raw * factor + offset (DBC semantics).
// Encoding saturates to the signal's valid range and never writes an undefined
// value: a NaN/inf input writes the signal's defined safe raw value.
#pragma once

#include <array>
#include <cstdint>

#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace can {

/// One DBC signal, little-endian (@1): bits start_bit .. start_bit + length - 1 of the
/// 64-bit little-endian payload word. raw_min/raw_max: raw values of the DBC [min|max].
template <class S>
struct SignalSpec {
  const char* name;
  std::uint8_t start_bit;
  std::uint8_t length;       ///< 1..63 bits
  bool is_signed;            ///< two's complement raw value
  S factor;                  ///< physical per raw count (> 0)
  S offset;                  ///< physical at raw 0
  S min;                     ///< smallest valid physical value (DBC min)
  S max;                     ///< largest valid physical value (DBC max)
  std::int64_t raw_min;      ///< raw value of min (exact, from the generator)
  std::int64_t raw_max;      ///< raw value of max (exact, from the generator)
  std::int64_t safe_raw;     ///< raw value written for a non-finite input (DBC GenSigStartValue)
};

/// True if the spec describes a representable little-endian signal inside 8 bytes.
template <class S>
constexpr bool spec_valid(const SignalSpec<S>& s) {
  return s.length >= 1 && s.length <= 63 && (s.start_bit + s.length) <= 64 && s.raw_min <= s.raw_max &&
         s.safe_raw >= s.raw_min && s.safe_raw <= s.raw_max && s.factor > S(0);
}

/// Bit mask of `length` ones.
constexpr std::uint64_t bit_mask(std::uint8_t length) {
  return length >= 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << length) - 1U);
}

/// Raw integer of a signal: extracted bits, sign-extended if the signal is signed. Reads only the
/// bytes the signal covers, in 32-bit arithmetic when its bits fit one 32-bit window (every ztrack
/// signal; a 32-bit MCU then needs no 64-bit shifts): ~10 instructions per byte.
template <class S>
constexpr std::int64_t get_raw(const SignalSpec<S>& s, const std::array<std::uint8_t, 8>& data) {
  const unsigned first = s.start_bit / 8U;
  const unsigned last = (s.start_bit + s.length - 1U) / 8U;
  const unsigned sh = s.start_bit % 8U;
  if (sh + s.length <= 32U) {
    std::uint32_t w = 0;
    for (unsigned i = last + 1U; i-- > first;) w = (w << 8U) | data[i];
    const std::uint32_t mask = s.length >= 32U ? ~std::uint32_t{0} : ((std::uint32_t{1} << s.length) - 1U);
    const std::uint32_t bits = (w >> sh) & mask;
    if (s.is_signed && ((bits >> (s.length - 1U)) & 1U) != 0U) {
      return static_cast<std::int64_t>(bits) - (std::int64_t{1} << s.length);
    }
    return static_cast<std::int64_t>(bits);
  }
  std::uint64_t w = 0;
  for (unsigned i = last + 1U; i-- > first;) w = (w << 8U) | data[i];
  const std::uint64_t bits = (w >> sh) & bit_mask(s.length);
  if (s.is_signed && ((bits >> (s.length - 1U)) & 1U) != 0U) {
    return static_cast<std::int64_t>(bits | ~bit_mask(s.length));
  }
  return static_cast<std::int64_t>(bits);
}

/// Writes the low `length` bits of raw into the signal's position (other bits untouched); touches
/// only the bytes the signal covers (32-bit arithmetic when it fits, as get_raw).
template <class S>
constexpr void put_raw(const SignalSpec<S>& s, std::int64_t raw, std::array<std::uint8_t, 8>& data) {
  const unsigned first = s.start_bit / 8U;
  const unsigned last = (s.start_bit + s.length - 1U) / 8U;
  const unsigned sh = s.start_bit % 8U;
  if (sh + s.length <= 32U) {
    const std::uint32_t mask = (s.length >= 32U ? ~std::uint32_t{0} : ((std::uint32_t{1} << s.length) - 1U)) << sh;
    const std::uint32_t v = (static_cast<std::uint32_t>(static_cast<std::uint64_t>(raw) & 0xFFFFFFFFU) << sh) & mask;
    for (unsigned i = first; i <= last; ++i) {
      const unsigned k = 8U * (i - first);
      const auto mb = static_cast<std::uint8_t>(mask >> k);
      data[i] = static_cast<std::uint8_t>((data[i] & ~mb) | (static_cast<std::uint8_t>(v >> k) & mb));
    }
    return;
  }
  const std::uint64_t mask = bit_mask(s.length) << sh;
  const std::uint64_t v = (static_cast<std::uint64_t>(raw) << sh) & mask;
  for (unsigned i = first; i <= last; ++i) {
    const unsigned k = 8U * (i - first);
    const auto mb = static_cast<std::uint8_t>(mask >> k);
    data[i] = static_cast<std::uint8_t>((data[i] & ~mb) | (static_cast<std::uint8_t>(v >> k) & mb));
  }
}

/// True if every raw value of the signal, and one count beyond, fits a 32-bit integer (then the
/// codec converts through int32: a hardware conversion on a 32-bit FPU instead of a 64-bit library call).
template <class S>
constexpr bool raw_fits_int32(const SignalSpec<S>& s) {
  return s.raw_min > -2147483647LL && s.raw_max < 2147483646LL;
}

/// Encodes an integer (enum, flag, counter) raw value, saturated to [raw_min, raw_max];
/// OutOfRange if it had to saturate, InvalidArgument (safe raw written) if the spec is invalid.
template <class S>
constexpr Status encode_raw(const SignalSpec<S>& s, std::int64_t raw, std::array<std::uint8_t, 8>& data) {
  if (!spec_valid(s)) return Status::InvalidArgument;
  Status st = Status::Ok;
  if (raw < s.raw_min) { raw = s.raw_min; st = Status::OutOfRange; }
  if (raw > s.raw_max) { raw = s.raw_max; st = Status::OutOfRange; }
  put_raw(s, raw, data);
  return st;
}

/// Physical -> raw, round((phys - offset) / factor) (DBC scaling), saturating at the raw counts
/// of [min, max]. NotFinite: the safe raw value was written. OutOfRange: the value lay more than
/// half a count outside [min, max] and was saturated.
template <class S>
Status encode(const SignalSpec<S>& s, S phys, std::array<std::uint8_t, 8>& data) {
  if (!spec_valid(s)) return Status::InvalidArgument;
  if (!m::isfinite(phys)) {
    put_raw(s, s.safe_raw, data);
    return Status::NotFinite;
  }
  const S x = m::counts_of<S>(phys - s.offset, s.factor);
  const S half = c<S>(0.5);
  std::int64_t raw = 0;
  Status st = Status::Ok;
  if (!m::isfinite(x) || x < static_cast<S>(s.raw_min) - half) {
    raw = (m::isfinite(x) || x < S(0)) ? s.raw_min : s.raw_max;
    st = Status::OutOfRange;
  } else if (x > static_cast<S>(s.raw_max) + half) {
    raw = s.raw_max;
    st = Status::OutOfRange;
  } else {
    if (raw_fits_int32(s) && x + half < static_cast<S>(2147483647LL)) {
      // floor(x + 1/2) through int32: y lies in [raw_min, raw_max + 1] and below 2^31 (float rounds a
      // raw_max within 64 of 2^31 to 2^31: the 64-bit path), so the cast is defined; trunc(y) - 1 for
      // a negative non-integer y is the floor (float(i) is exact below 2^24; above, y is an integer).
      const S y = x + half;
      std::int32_t i = m::trunc_to<std::int32_t>(y);
      if (static_cast<S>(i) > y) --i;
      raw = i > s.raw_max ? s.raw_max : (i < s.raw_min ? s.raw_min : i);
    } else {
      // Clamped in S before the cast: near a 63-bit raw_max, S(raw_max) rounds up to 2^63 and the
      // rounded value would not fit std::int64_t (UB).
      const S r = m::floor(x + half);
      raw = r >= static_cast<S>(s.raw_max)
                ? s.raw_max
                : (r <= static_cast<S>(s.raw_min) ? s.raw_min : m::trunc_to<std::int64_t>(r));
    }
  }
  put_raw(s, raw, data);
  return st;
}

/// Raw -> physical, raw * factor + offset (DBC scaling); OutOfRange if the raw value lies
/// outside [raw_min, raw_max] (value still returned, unclamped).
template <class S>
Result<S> decode(const SignalSpec<S>& s, const std::array<std::uint8_t, 8>& data) {
  if (!spec_valid(s)) return {S(0), Status::InvalidArgument};
  const std::int64_t raw = get_raw(s, data);
  // Through int32 when the signal's raw values fit (same value, hardware conversion on the MCU);
  // for Fixed an exactly rounded raw / n when the factor is 1/n (m::from_counts).
  const bool fits32 = raw_fits_int32(s) && raw >= -2147483647LL && raw <= 2147483647LL;
  const S phys = m::from_counts<S>(raw, fits32, s.factor) + s.offset;
  const bool in_range = raw >= s.raw_min && raw <= s.raw_max;
  return {phys, in_range ? Status::Ok : Status::OutOfRange};
}

/// Raw integer value of an enum/flag/counter signal; OutOfRange outside [raw_min, raw_max].
template <class S>
constexpr Result<std::int64_t> decode_raw(const SignalSpec<S>& s, const std::array<std::uint8_t, 8>& data) {
  if (!spec_valid(s)) return {0, Status::InvalidArgument};
  const std::int64_t raw = get_raw(s, data);
  return {raw, (raw >= s.raw_min && raw <= s.raw_max) ? Status::Ok : Status::OutOfRange};
}

}  // namespace can
}  // namespace ztrack
