// libFuzzer target over the result reader's bytes: the whole-file checksum gate
// (analysis/results/file_checksum.hpp) and, behind it, libhdf5's parser of files whose checksum an
// attacker recomputed. The fuzzer input is an edit script applied to a copy of a valid result file
// (fuzz_result_common.hpp: HMCO_FUZZ_RESULT_FILES):
//   byte 0: which base file;
//   byte 1: mode — bit 0: re-stamp the whole-file checksum after the edits (stamp_file_checksum);
//           bit 1: recompute HDF5's own lookup3 checksums of its metadata structures after them;
//   then edits of 5 bytes each: op, a 24-bit little-endian argument, value; op % 9 =
//     0 set byte, 1 xor byte, 2 insert byte, 3 erase byte (the argument an offset, modulo the current
//     size), 4 truncate at offset, 5 append value+1 bytes of `value`, 6 copy value+1 bytes from offset
//     to offset/2, 7 / 8 change a byte inside one of HDF5's metadata structures of the base (the
//     global heap of the variable-length strings, object headers, B-trees, fractal heaps, the
//     superblock; tests/analysis/hdf5_metadata.hpp): argument bits 0–7 pick the structure, bits 8–23
//     the byte in it, set (7) or xor (8) with `value`.
// Allowed answers:
//   not re-stamped: success when the bytes equal the base file's, FormatError otherwise, from
//     read_results in this process (the gate refuses before libhdf5 parses a byte);
//   re-stamped: success or FormatError from the reader process (read_untrusted), never a crash of
//     this process; success when nothing after the user block changed.
// Anything else — a success on changed bytes without a new stamp, another exception, a crash or a
// sanitizer report in this process — is a bug.
// Built by tests/fuzz/CMakeLists.txt (asan preset, -fsanitize=fuzzer).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "analysis/results/file_checksum.hpp"
#include "analysis/results/result_reader.hpp"
#include "tests/fuzz/fuzz_result_common.hpp"

namespace {

constexpr const char* kName = "fuzz_result_bytes";
constexpr int kMaxEdits = 64;
constexpr unsigned kRestamp = 1, kFixHdf5Checksums = 2;

std::vector<std::uint8_t> edited(const hmco::fuzz::BaseFile& base, hmco::fuzz::Input& in, unsigned mode) {
  std::vector<std::uint8_t> b = base.bytes;
  for (int e = 0; e < kMaxEdits && !in.empty(); ++e) {
    const std::uint8_t op = in.u8() % 9;
    const std::uint32_t raw = in.u24();
    const std::uint8_t value = in.u8();
    const std::size_t n = b.size();
    switch (op) {
      case 0:
        if (n) b[raw % n] = value;
        break;
      case 1:
        if (n) b[raw % n] ^= value;
        break;
      case 2:
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(raw % (n + 1)), value);
        break;
      case 3:
        if (n) b.erase(b.begin() + static_cast<std::ptrdiff_t>(raw % n));
        break;
      case 4:
        b.resize(raw % (n + 1));
        break;
      case 5:
        b.insert(b.end(), std::size_t{value} + 1, value);
        break;
      case 6:
        if (n) {
          const std::size_t from = raw % n, to = from / 2, len = std::min<std::size_t>(std::size_t{value} + 1, n - from);
          std::copy(b.begin() + static_cast<std::ptrdiff_t>(from), b.begin() + static_cast<std::ptrdiff_t>(from + len),
                    b.begin() + static_cast<std::ptrdiff_t>(to));  // to ≤ from: a forward copy is safe
        }
        break;
      default:  // 7, 8: inside a metadata structure (its checksum is fixed below when the mode says so)
        if (!base.regions.empty()) {
          const hmco::testing::MetadataRegion& r = base.regions[(raw & 0xff) % base.regions.size()];
          if (r.end <= b.size() && r.end > r.begin) {
            const std::size_t at = r.begin + (raw >> 8) % (r.end - r.begin);
            b[at] = op == 7 ? value : static_cast<std::uint8_t>(b[at] ^ value);
          }
        }
        break;
    }
  }
  if (mode & kFixHdf5Checksums) hmco::testing::fix_checksums(b, base.regions);
  return b;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)hmco::fuzz::base_files(kName);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& bases = hmco::fuzz::base_files(kName);
  hmco::fuzz::Input in(data, size);
  const hmco::fuzz::BaseFile& base = bases[in.u8() % bases.size()];
  const unsigned mode = in.u8();
  const std::vector<std::uint8_t> bytes = edited(base, in, mode);
  const std::string& path = hmco::fuzz::scratch_path(kName);
  hmco::fuzz::write_bytes(path, bytes.data(), bytes.size());
  if (mode & kRestamp) {
    if (bytes.size() < hmco::results::kUserBlockBytes) return 0;  // nothing to stamp: the gate's case
    try {
      hmco::results::stamp_file_checksum(path);
    } catch (const std::exception& e) {
      hmco::fuzz::fail(kName, std::string("stamp_file_checksum failed: ") + e.what());
    }
    const bool unchanged = bytes.size() == base.bytes.size() &&
                           std::equal(bytes.begin() + hmco::results::kUserBlockBytes, bytes.end(),
                                      base.bytes.begin() + hmco::results::kUserBlockBytes);
    try {
      hmco::fuzz::read_untrusted(path);
    } catch (const hmco::results::FormatError& e) {
      if (unchanged) hmco::fuzz::fail(kName, "a re-stamped copy of " + base.path + " was refused: " + e.what());
    } catch (const std::exception& e) {
      hmco::fuzz::fail(kName, std::string("unexpected exception (not FormatError) for a re-stamped file: ") + e.what());
    }
    return 0;
  }
  const bool unchanged = bytes == base.bytes;
  try {
    hmco::results::ReadOptions options;
    options.verify_checksum = true;
    const hmco::results::ResultFile f = hmco::results::read_results(path, options);
    if (!unchanged)
      hmco::fuzz::fail(kName, "read_results accepted a file whose bytes differ from the written file (base " +
                                  base.path + ", " + std::to_string(bytes.size()) + " bytes)");
    (void)f;
  } catch (const hmco::results::FormatError& e) {
    if (unchanged) hmco::fuzz::fail(kName, "read_results rejected an unchanged copy of " + base.path + ": " + e.what());
  } catch (const std::exception& e) {
    hmco::fuzz::fail(kName, std::string("unexpected exception (not FormatError): ") + e.what());
  }
  return 0;
}
