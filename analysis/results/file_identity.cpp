#include "analysis/results/file_identity.hpp"

#include <sys/stat.h>
#include <unistd.h>

namespace hmco::results {
namespace {

FileId id_of(const struct stat& st) { return {static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino), true}; }

}  // namespace

FileId file_id(const std::string& path, bool follow) {
  struct stat st {};
  if ((follow ? ::stat(path.c_str(), &st) : ::lstat(path.c_str(), &st)) != 0) return {};
  return id_of(st);
}

FileId file_id_of(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return {};
  return id_of(st);
}

bool remove_if_same(const std::string& path, const FileId& id) noexcept {
  // The check and the unlink are two steps; only a process that renames onto the output's working
  // files while this one holds the output's lock (no hmco command does) could slip between them.
  if (!id.present || file_id(path, false) != id) return false;
  return ::unlink(path.c_str()) == 0;
}

}  // namespace hmco::results
