#pragma once
// Shared by the result-file fuzzers (fuzz_result_bytes.cpp, fuzz_result_values.cpp): the base files
// they edit, a scratch path per process, a byte reader over the fuzzer input, and the rule that every
// answer other than success or results::FormatError is a bug.
//
// Base files: HMCO_FUZZ_RESULT_FILES = ':'-separated paths of small valid result files (written by
// .ci/reliability with the Release hmco from tests/fuzz/data/*.toml). Each is read back once at start;
// a base that does not read is a set-up error (exit 2), not a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "analysis/results/result_reader.hpp"

namespace hmco::fuzz {

struct BaseFile {
  std::string path;
  std::vector<std::uint8_t> bytes;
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
      out.push_back({path, read_bytes(path)});
    }
    if (out.empty()) {
      std::fprintf(stderr, "%s: set HMCO_FUZZ_RESULT_FILES to ':'-separated valid result files\n", fuzzer);
      std::exit(2);
    }
    return out;
  }();
  return bases;
}

// A scratch file of this process (libFuzzer -jobs/-fork run several processes), removed at exit.
inline const std::string& scratch_path(const char* fuzzer) {
  static const std::string path = [fuzzer] {
    const char* tmp = std::getenv("TMPDIR");
    std::string p = std::string(tmp && *tmp ? tmp : "/tmp") + "/" + fuzzer + "." + std::to_string(::getpid()) + ".h5";
    return p;
  }();
  static const bool registered = [] {
    std::atexit([] {
      std::error_code error;
      std::filesystem::remove(path, error);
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

}  // namespace hmco::fuzz
