#include "analysis/results/file_checksum.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "analysis/results/input_file.hpp"
#include "analysis/results/result_reader.hpp"

namespace hmco::results {
namespace {

// Closes a file descriptor on scope exit.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

[[noreturn]] void io_failure(const std::string& path, const char* what) {
  throw std::runtime_error(path + ": " + what + ": " + std::strerror(errno));
}

// CRC of [from, to) of an open file, read sequentially in 1 MiB pieces.
std::uint32_t crc_of_range(int fd, std::int64_t from, std::int64_t to, const std::string& path) {
  std::vector<unsigned char> buffer(std::size_t{1} << 20);
  std::uint32_t crc = 0;
  for (std::int64_t at = from; at < to;) {
    const std::size_t want = static_cast<std::size_t>(std::min<std::int64_t>(to - at, static_cast<std::int64_t>(buffer.size())));
    const ssize_t got = ::pread(fd, buffer.data(), want, at);
    if (got < 0) {
      if (errno == EINTR) continue;
      io_failure(path, "read");
    }
    if (got == 0) throw FormatError(path + ": the file ended while its checksum was computed (truncated?)");
    crc = crc32_update(crc, buffer.data(), static_cast<std::size_t>(got));
    at += got;
  }
  return crc;
}

std::string user_block_text(std::uint32_t crc, std::int64_t size) {
  char text[128];
  std::snprintf(text, sizeof text, "%scrc32 %08" PRIx32 "\nsize %" PRId64 "\n", kUserBlockMagic, crc, size);
  return text;
}

}  // namespace

std::uint32_t crc32_update(std::uint32_t crc, const void* bytes, std::size_t size) {
  const auto* p = static_cast<const Bytef*>(bytes);
  uLong c = crc;
  while (size > 0) {  // zlib takes uInt lengths
    const uInt piece = static_cast<uInt>(std::min<std::size_t>(size, std::size_t{1} << 30));
    c = ::crc32(c, p, piece);
    p += piece;
    size -= piece;
  }
  return static_cast<std::uint32_t>(c);
}

void stamp_file_checksum(const std::string& path) {
  Fd f{::open(path.c_str(), O_RDWR | O_CLOEXEC | O_NOFOLLOW)};
  if (f.fd < 0) io_failure(path, "open to stamp the checksum");
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) io_failure(path, "fstat");
  const std::int64_t size = st.st_size;
  if (size < static_cast<std::int64_t>(kUserBlockBytes))
    throw std::runtime_error(path + ": shorter than its user block; not an hmco result file");
  const std::uint32_t crc = crc_of_range(f.fd, static_cast<std::int64_t>(kUserBlockBytes), size, path);
  std::string block = user_block_text(crc, size);
  block.resize(kUserBlockBytes, '\0');
  for (std::size_t done = 0; done < block.size();) {
    const ssize_t n = ::pwrite(f.fd, block.data() + done, block.size() - done, static_cast<off_t>(done));
    if (n < 0) {
      if (errno == EINTR) continue;
      io_failure(path, "write the checksum");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(f.fd) != 0) io_failure(path, "fsync");
  const int fd = f.fd;
  f.fd = -1;
  if (::close(fd) != 0) io_failure(path, "close");
}

void verify_file_checksum(const std::string& path) {
  InputFile input(path);  // a FIFO is refused, never waited on
  if (!input.ok()) {
    if (input.missing() || input.error() == 0) throw FormatError(path + ": " + input.problem());
    errno = input.error();
    io_failure(path, "open");
  }
  Fd f{input.release()};
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) io_failure(path, "fstat");
  char block[kUserBlockBytes + 1] = {};
  const ssize_t got = st.st_size >= static_cast<off_t>(kUserBlockBytes) ? ::pread(f.fd, block, kUserBlockBytes, 0) : 0;
  if (got < 0) io_failure(path, "read");
  const std::size_t magic = std::strlen(kUserBlockMagic);
  if (got != static_cast<ssize_t>(kUserBlockBytes) || std::memcmp(block, kUserBlockMagic, magic) != 0) {
    if (st.st_size >= 8 && std::memcmp(block, "HMCOJRNL", 8) == 0)
      throw FormatError(path + ": the journal of an unfinished `hmco run` (finish it with `hmco run ... --resume`; "
                               "`hmco summarize` reads it as it is)");
    if (st.st_size >= 8 && std::memcmp(block, "\x89HDF\r\n\x1a\n", 8) == 0)
      throw FormatError(path + ": an HDF5 file without hmco's checksum block (not an hmco result file, or written "
                               "by an hmco older than result schema 2)");
    throw FormatError(path + ": not an hmco result file (no HMCO-RESULT block at its start)");
  }
  unsigned crc_stored = 0;
  long long size_stored = -1;
  char tail = 0;
  if (std::sscanf(block + magic, "crc32 %8x\nsize %lld%c", &crc_stored, &size_stored, &tail) != 3 || tail != '\n' ||
      user_block_text(crc_stored, size_stored) != std::string(block, std::strlen(block)) ||
      std::any_of(block + std::strlen(block), block + kUserBlockBytes, [](char c) { return c != '\0'; }))
    throw FormatError(path + ": the HMCO-RESULT block at the file's start is damaged");
  if (size_stored != static_cast<long long>(st.st_size))
    throw FormatError(path + ": the file has " + std::to_string(st.st_size) + " bytes but was written with " +
                      std::to_string(size_stored) + " (truncated or appended to)");
  const std::uint32_t crc = crc_of_range(f.fd, static_cast<std::int64_t>(kUserBlockBytes), st.st_size, path);
  if (crc != crc_stored) {
    char text[96];
    std::snprintf(text, sizeof text, "checksum mismatch (crc32 %08" PRIx32 ", written as %08x)", crc, crc_stored);
    throw FormatError(path + ": " + text + ": the file was damaged or modified after hmco wrote it");
  }
}

}  // namespace hmco::results
