#pragma once
// Which file a name refers to, by identity (device and inode) rather than by spelling: one file has
// one identity under every path that reaches it (`./x`, `d/../x`, a symlink, a hard link), and a
// file that replaced another under the same name has a different one. Commands compare their
// outputs with their inputs this way, and delete or publish only the file they created themselves.
#include <cstdint>
#include <string>

namespace hmco::results {

struct FileId {
  std::uint64_t device = 0, inode = 0;
  bool present = false;  // something was there
  friend bool operator==(const FileId&, const FileId&) = default;
};

// The file at `path`: symlinks followed (`follow`) or the name itself; not present if nothing is.
FileId file_id(const std::string& path, bool follow);
// The file an open descriptor refers to; not present if fstat fails.
FileId file_id_of(int fd);

// Deletes `path` only while it is still the file `id` (one this process created): a file that
// replaced it under the same name is left alone. True if deleted; never throws.
bool remove_if_same(const std::string& path, const FileId& id) noexcept;

}  // namespace hmco::results
