#pragma once
// Shared by the result-file fuzzers (fuzz_result_bytes.cpp, fuzz_result_values.cpp): the base files
// they edit and HDF5's metadata structures in them, a scratch path per process, a byte reader over
// the fuzzer input, the edit of metadata bytes that keeps HDF5's own checksums valid, the reading of
// a crafted file as the product reads it, and the rule that every answer other than success or
// results::FormatError is a bug.
//
// Base files: HMCO_FUZZ_RESULT_FILES = ':'-separated paths of small valid result files (written by
// tests/fuzz/run_fuzzer.sh with this tree's hmco from tests/fuzz/data/*.toml). Each is read back once
// at start; a base that does not read is a set-up error (exit 2), not a finding.
//
// A file whose whole-file checksum was re-stamped after its bytes changed is what an attacker can
// make: libhdf5 then parses hostile structures, and it crashes on some of them. The product never
// lets libhdf5 parse such a file in its own process (analysis/results/reader_process.hpp), and
// neither do the fuzzers: read_untrusted() reads it in a reader process, where a crash is a
// FormatError. (A sanitizer report inside that child ends the child too, so it counts as a crash
// contained; our own reading code gets its sanitizer coverage from the files whose HDF5 structure
// the HDF5 library wrote, which are read in the fuzzer's process.)
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "analysis/results/file_checksum.hpp"
#include "analysis/results/reader_process.hpp"
#include "analysis/results/result_reader.hpp"
#include "tests/analysis/hdf5_metadata.hpp"

namespace hmco::fuzz {

struct BaseFile {
  std::string path;
  std::vector<std::uint8_t> bytes;
  std::vector<hmco::testing::MetadataRegion> regions;  // HDF5's metadata structures in `bytes`
};

inline std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::fprintf(stderr, "fuzz: cannot write scratch file %s\n", path.c_str());
    std::exit(2);
  }
}

// The base files, loaded on first use; exits 2 with a message when none is usable.
inline const std::vector<BaseFile>& base_files(const char* fuzzer) {
  static const std::vector<BaseFile> bases = [fuzzer] {
    std::vector<BaseFile> out;
    const char* list = std::getenv("HMCO_FUZZ_RESULT_FILES");
    std::string rest = list ? list : "";
    while (!rest.empty()) {
      const std::size_t colon = rest.find(':');
      const std::string path = rest.substr(0, colon);
      rest = colon == std::string::npos ? "" : rest.substr(colon + 1);
      if (path.empty()) continue;
      try {
        hmco::results::ReadOptions options;
        options.verify_checksum = true;
        (void)hmco::results::read_results(path, options);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: base file %s does not read: %s\n", fuzzer, path.c_str(), e.what());
        std::exit(2);
      }
      BaseFile base{path, read_bytes(path), {}};
      base.regions = hmco::testing::metadata_regions(base.bytes);
      out.push_back(std::move(base));
    }
    if (out.empty()) {
      std::fprintf(stderr, "%s: set HMCO_FUZZ_RESULT_FILES to ':'-separated valid result files\n", fuzzer);
      std::exit(2);
    }
    return out;
  }();
  // The bases are shared by the fuzzers that run at the same time: a harness that wrote into one
  // (through a link, a mapping) would fail the others. Checked when this process ends.
  static const bool checked_at_exit = [] {
    std::atexit([] {
      for (const BaseFile& base : bases)
        if (read_bytes(base.path) != base.bytes) {
          std::fprintf(stderr, "fuzz: the harness modified the shared base file %s\n", base.path.c_str());
          std::_Exit(1);
        }
    });
    return true;
  }();
  (void)checked_at_exit;
  return bases;
}

// A scratch file of this process (libFuzzer -jobs/-fork run several processes), removed at exit
// with its siblings (the same name with a suffix: an external file, a foreign copy).
inline const std::string& scratch_path(const char* fuzzer) {
  static const std::string path = [fuzzer] {
    const char* tmp = std::getenv("TMPDIR");
    std::string p = std::string(tmp && *tmp ? tmp : "/tmp") + "/" + fuzzer + "." + std::to_string(::getpid()) + ".h5";
    return p;
  }();
  static const bool registered = [] {
    std::atexit([] {
      std::error_code error;
      const std::filesystem::path self(path);
      const std::string stem = self.filename().string();
      for (const auto& entry : std::filesystem::directory_iterator(self.parent_path(), error))
        if (entry.path().filename().string().rfind(stem, 0) == 0) std::filesystem::remove(entry.path(), error);
    });
    return true;
  }();
  (void)registered;
  return path;
}

// Sequential reader over the fuzzer input; past the end every value is 0.
class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return at_ >= size_; }
  std::size_t remaining() const { return at_ < size_ ? size_ - at_ : 0; }
  std::uint8_t u8() { return at_ < size_ ? data_[at_++] : 0; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u24() { return u8() | (std::uint32_t{u8()} << 8) | (std::uint32_t{u8()} << 16); }
  std::uint32_t u32() { return u16() | (std::uint32_t{u16()} << 16); }
  std::uint64_t u64() { return u32() | (std::uint64_t{u32()} << 32); }
  // Up to `n` bytes (fewer at the end of the input).
  std::string bytes(std::size_t n) {
    n = std::min(n, remaining());
    std::string s(reinterpret_cast<const char*>(data_ + at_), n);
    at_ += n;
    return s;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

[[noreturn]] inline void fail(const char* fuzzer, const std::string& what) {
  std::fprintf(stderr, "%s: %s\n", fuzzer, what.c_str());
  std::abort();
}

// One change inside HDF5's metadata: region `pick` (of `regions`), the byte at `offset` within it
// (both taken modulo), changed by `how` (set, xor, add, or eight bytes of `value` from there), after
// which every checksummed structure's lookup3 is recomputed.
inline void edit_metadata(std::vector<std::uint8_t>& b, const std::vector<hmco::testing::MetadataRegion>& regions,
                          std::uint32_t pick, std::uint32_t offset, std::uint8_t how, std::uint8_t value) {
  if (regions.empty()) return;
  const hmco::testing::MetadataRegion& r = regions[pick % regions.size()];
  if (r.end > b.size() || r.end <= r.begin) return;
  const std::size_t at = r.begin + offset % (r.end - r.begin);
  switch (how % 4) {
    case 0: b[at] = value; break;
    case 1: b[at] ^= value; break;
    case 2: b[at] = static_cast<std::uint8_t>(b[at] + value); break;
    default:
      for (std::size_t i = at; i < std::min(at + 8, r.end); ++i) b[i] = value;
  }
  hmco::testing::fix_checksums(b, regions);
}

// Reads the file at `path` as the product reads a file it did not write: in a reader process, which
// runs read_results (checksum on) and then `also` on the result. Returns normally on success and
// throws results::FormatError for a refused file (a crash of libhdf5 included); any other exception
// is the caller's finding.
// At exit, how many of these reads ended in a crash of the reader process (stderr, for the log).
inline void read_untrusted(const std::string& path,
                           const std::function<void(const hmco::results::ResultFile&)>& also = {}) {
  static std::int64_t reads = 0, crashes = 0;
  static const bool registered = [] {
    std::atexit([] {
      std::fprintf(stderr,
                   "read_untrusted: %lld reads of crafted files, %lld of them ended in a crash of the reader "
                   "process (contained)\n",
                   static_cast<long long>(reads), static_cast<long long>(crashes));
    });
    return true;
  }();
  (void)registered;
  ++reads;
  try {
    hmco::results::in_reader_process(
        path,
        [&](const hmco::results::SendToParent& send) {
          hmco::results::ReadOptions options;
          options.verify_checksum = true;
          const hmco::results::ResultFile f = hmco::results::read_results(path, options);
          if (also) also(f);
          send("read");
        },
        [](std::string_view) {});
  } catch (const hmco::results::FormatError& e) {
    crashes += std::strstr(e.what(), "libhdf5 failed while parsing") != nullptr;
    throw;
  }
}

}  // namespace hmco::fuzz
