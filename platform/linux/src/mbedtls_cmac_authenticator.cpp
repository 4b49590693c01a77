// AES-128-CMAC through mbedTLS's cipher/CMAC API (mbedtls/cmac.h).
#include "ztrack/platform/linux/mbedtls_cmac_authenticator.hpp"

#include <mbedtls/cipher.h>
#include <mbedtls/cmac.h>
#include <mbedtls/platform_util.h>
#include <sys/stat.h>

#include <cctype>
#include <fstream>
#include <iterator>

namespace ztrack {
namespace platform {

MbedTlsCmacAuthenticator::~MbedTlsCmacAuthenticator() {
  for (auto& k : keys_) mbedtls_platform_zeroize(k.data(), k.size());
}

Status MbedTlsCmacAuthenticator::set_key(std::uint8_t slot, const std::uint8_t (&key)[kKeyBytes]) {
  if (slot >= kSlots) {
    error_ = "key slot " + std::to_string(slot) + " does not exist";
    return Status::InvalidArgument;
  }
  for (std::size_t i = 0; i < kKeyBytes; ++i) keys_[slot][i] = key[i];
  present_[slot] = true;
  return Status::Ok;
}

Status MbedTlsCmacAuthenticator::clear_key(std::uint8_t slot) {
  if (slot >= kSlots) return Status::InvalidArgument;
  mbedtls_platform_zeroize(keys_[slot].data(), kKeyBytes);
  present_[slot] = false;
  return Status::Ok;
}

namespace {
int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

Status MbedTlsCmacAuthenticator::load_key_file(std::uint8_t slot, const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
    error_ = path + ": not a readable regular file";
    return Status::InvalidArgument;
  }
  if ((st.st_mode & 077) != 0) {
    error_ = path + ": key file must not be accessible by group or others (chmod 600)";
    return Status::InvalidArgument;
  }
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())) != 0) text.pop_back();
  std::uint8_t key[kKeyBytes] = {};
  bool good = in.good() || in.eof();
  good = good && text.size() == 2 * kKeyBytes;
  for (std::size_t i = 0; good && i < kKeyBytes; ++i) {
    const int hi = hex_value(text[2 * i]);
    const int lo = hex_value(text[2 * i + 1]);
    good = hi >= 0 && lo >= 0;
    if (good) key[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  mbedtls_platform_zeroize(&text[0], text.size());
  if (!good) {
    mbedtls_platform_zeroize(key, sizeof key);
    error_ = path + ": must hold exactly 32 hex digits (one AES-128 key)";
    return Status::InvalidArgument;
  }
  const Status s = set_key(slot, key);
  mbedtls_platform_zeroize(key, sizeof key);
  return s;
}

Status MbedTlsCmacAuthenticator::compute(std::uint8_t slot, const route::ConstBytes* parts, std::size_t n_parts,
                                         std::uint8_t* tag) const {
  if (tag == nullptr || (parts == nullptr && n_parts != 0)) return Status::InvalidArgument;
  for (std::size_t i = 0; i < n_parts; ++i) {
    if (parts[i].data == nullptr && parts[i].size != 0) return Status::InvalidArgument;
  }
  if (slot >= kSlots || !present_[slot]) {
    error_ = "key slot " + std::to_string(slot) + " holds no key";
    return Status::NotReady;
  }
  const mbedtls_cipher_info_t* info = mbedtls_cipher_info_from_type(MBEDTLS_CIPHER_AES_128_ECB);
  mbedtls_cipher_context_t ctx;
  mbedtls_cipher_init(&ctx);
  int rc = info == nullptr ? -1 : mbedtls_cipher_setup(&ctx, info);
  if (rc == 0) rc = mbedtls_cipher_cmac_starts(&ctx, keys_[slot].data(), 8 * kKeyBytes);
  for (std::size_t i = 0; rc == 0 && i < n_parts; ++i) {
    if (parts[i].size != 0) rc = mbedtls_cipher_cmac_update(&ctx, parts[i].data, parts[i].size);
  }
  if (rc == 0) rc = mbedtls_cipher_cmac_finish(&ctx, tag);
  mbedtls_cipher_free(&ctx);
  if (rc != 0) {
    error_ = "mbedtls CMAC failed: " + std::to_string(rc);
    return Status::InvalidArgument;
  }
  return Status::Ok;
}

Status MbedTlsCmacAuthenticator::verify(std::uint8_t slot, const route::ConstBytes* parts, std::size_t n_parts,
                                        const std::uint8_t* tag, std::size_t tag_len) const {
  if (tag == nullptr || tag_len == 0 || tag_len > kTagBytes) return Status::InvalidArgument;
  std::uint8_t expected[kTagBytes];
  const Status s = compute(slot, parts, n_parts, expected);
  if (s != Status::Ok) return s;
  std::uint8_t diff = 0;  // constant time over tag_len: no early exit on the first differing byte
  for (std::size_t i = 0; i < tag_len; ++i) diff = static_cast<std::uint8_t>(diff | (expected[i] ^ tag[i]));
  mbedtls_platform_zeroize(expected, sizeof expected);
  return diff == 0 ? Status::Ok : Status::CorruptInput;
}

}  // namespace platform
}  // namespace ztrack
