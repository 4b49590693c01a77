// File-backed route counter with atomic replace (rename(2) over the old record).
#include "ztrack/platform/linux/file_counter_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include "ztrack/route/crc32.hpp"

namespace ztrack {
namespace platform {

namespace {
std::uint32_t crc_of(const std::string& digits) {
  return route::crc32_iso_hdlc(reinterpret_cast<const std::uint8_t*>(digits.data()), digits.size());
}
std::string dir_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}
}  // namespace

Status FileCounterStore::load(std::uint64_t& value) const {
  std::ifstream in(path_, std::ios::binary);
  if (!in.is_open()) {
    if (errno == ENOENT) {
      error_ = path_ + ": no counter record (not provisioned)";
      return Status::NotReady;
    }
    error_ = path_ + ": " + std::strerror(errno);
    return Status::CorruptInput;
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  char digits[24] = {};
  unsigned crc = 0;
  int used = 0;
  const bool parsed = text.size() < 80 &&
                      std::sscanf(text.c_str(), "ztrack-counter 1 %20[0-9] %8x\n%n", digits, &crc, &used) == 2 &&
                      static_cast<std::size_t>(used) == text.size();
  if (!parsed || crc_of(digits) != crc) {
    error_ = path_ + ": counter record corrupt";
    return Status::CorruptInput;
  }
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(digits, &end, 10);
  if (errno != 0 || end == digits || *end != '\0') {
    error_ = path_ + ": counter value out of range";
    return Status::CorruptInput;
  }
  value = static_cast<std::uint64_t>(v);
  return Status::Ok;
}

Status FileCounterStore::store(std::uint64_t value) {
  std::uint64_t old = 0;
  const Status s = load(old);
  if (s != Status::Ok) return s;
  if (value < old) {
    error_ = path_ + ": the counter only grows (" + std::to_string(value) + " < " + std::to_string(old) + ")";
    return Status::InvalidArgument;
  }
  return write_atomically(value);
}

Status FileCounterStore::provision(std::uint64_t value) { return write_atomically(value); }

Status FileCounterStore::write_atomically(std::uint64_t value) {
  const std::string digits = std::to_string(value);
  char record[80];
  const int len = std::snprintf(record, sizeof record, "ztrack-counter 1 %s %08" PRIx32 "\n", digits.c_str(),
                                crc_of(digits));
  const std::string tmp = path_ + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) {
    error_ = tmp + ": " + std::strerror(errno);
    return Status::InvalidArgument;
  }
  const bool written = ::write(fd, record, static_cast<std::size_t>(len)) == len && ::fsync(fd) == 0;
  const int saved = errno;
  ::close(fd);
  if (!written) {
    ::unlink(tmp.c_str());
    error_ = tmp + ": " + std::strerror(saved);
    return Status::InvalidArgument;
  }
  if (::rename(tmp.c_str(), path_.c_str()) != 0) {
    error_ = path_ + ": rename: " + std::strerror(errno);
    ::unlink(tmp.c_str());
    return Status::InvalidArgument;
  }
  const int dfd = ::open(dir_of(path_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {  // make the rename itself durable
    ::fsync(dfd);
    ::close(dfd);
  }
  error_.clear();
  return Status::Ok;
}

}  // namespace platform
}  // namespace ztrack
