#pragma once
// Whole-file checksum of a finished result file, kept in the file's HDF5 user block.
//
// HDF5 leaves the first kUserBlockBytes of the file to the application and starts its own data after
// them; hmco writes there, once the file is complete and closed, a short text:
//     HMCO-RESULT\n
//     crc32 <8 lower-case hex digits>\n
//     size <file size in bytes, decimal>\n
// followed by NUL bytes up to kUserBlockBytes. The CRC-32 (zlib's, = Python's zlib.crc32) covers
// bytes [kUserBlockBytes, size). Every hmco reader verifies it before HDF5 parses anything, so a
// changed byte anywhere in the file (data, attribute, heap or HDF5's own metadata) is a FormatError
// instead of silently different numbers or a crash inside libhdf5. Result files are written once
// and never modified in place, so the checksum stays valid for the file's lifetime. A checksum an
// attacker recomputed passes, though: that file is parsed only in a reader process
// (reader_process.hpp), where a crash of libhdf5 is a FormatError too.
#include <cstddef>
#include <cstdint>
#include <string>

namespace hmco::results {

inline constexpr std::size_t kUserBlockBytes = 512;
inline constexpr const char* kUserBlockMagic = "HMCO-RESULT\n";

// CRC-32 of `bytes` continuing from `crc` (0 to start).
std::uint32_t crc32_update(std::uint32_t crc, const void* bytes, std::size_t size);

// Computes the checksum of the closed HDF5 file `path` (created with a kUserBlockBytes user block),
// writes the user block and fsyncs the file. Throws std::runtime_error naming the path on I/O errors.
void stamp_file_checksum(const std::string& path);

// Throws FormatError (result_reader.hpp) naming `path` if the user block is missing or malformed,
// the file's size differs from the recorded one (truncated or extended), or the checksum differs.
void verify_file_checksum(const std::string& path);

}  // namespace hmco::results
