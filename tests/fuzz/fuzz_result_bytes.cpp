// libFuzzer target over the result reader's first line of defence, the whole-file checksum
// (analysis/results/file_checksum.hpp): libhdf5 has known crashes on malformed files, so a result
// file whose bytes changed in any way after hmco wrote it must be rejected with results::FormatError
// before HDF5 parses it. The fuzzer input is an edit script applied to a copy of a valid result file
// (fuzz_result_common.hpp: HMCO_FUZZ_RESULT_FILES):
//   byte 0: which base file;
//   then edits of 5 bytes each: op, offset (24-bit little-endian, taken modulo the current size), value
//     op % 7 = 0 set byte, 1 xor byte, 2 insert byte, 3 erase byte, 4 truncate at offset,
//              5 append value+1 bytes of `value`, 6 copy value+1 bytes from offset to offset/2.
// The edited file is written to a scratch file and read with read_results (checksum verification on).
// Allowed: success when the edited bytes equal the base file's, FormatError otherwise. A success on
// changed bytes, any other exception, a crash or a sanitizer report is a bug.
// Built by .ci/reliability with clang -fsanitize=fuzzer,address,undefined (not part of the CMake build).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "analysis/results/result_reader.hpp"
#include "tests/fuzz/fuzz_result_common.hpp"

namespace {

constexpr const char* kName = "fuzz_result_bytes";
constexpr int kMaxEdits = 64;

std::vector<std::uint8_t> edited(const std::vector<std::uint8_t>& base, hmco::fuzz::Input& in) {
  std::vector<std::uint8_t> b = base;
  for (int e = 0; e < kMaxEdits && !in.empty(); ++e) {
    const std::uint8_t op = in.u8() % 7;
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
    }
  }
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
  const std::vector<std::uint8_t> bytes = edited(base.bytes, in);
  const std::string& path = hmco::fuzz::scratch_path(kName);
  hmco::fuzz::write_bytes(path, bytes.data(), bytes.size());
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
