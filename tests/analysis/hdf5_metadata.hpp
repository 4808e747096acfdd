#pragma once
// HDF5's own metadata inside a result file, located by signature, so that tests and fuzzers can
// change bytes in it and make the file consistent again the way an attacker can: HDF5's checksum
// of the structure (Jenkins lookup3) recomputed, then hmco's whole-file checksum re-stamped. What
// then reaches the readers is libhdf5's parser on hostile structures, not a checksum refusal.
//
// Structures (HDF5 file format spec, version 2 superblock, as hmco writes with libver V18):
//   checksummed — superblock (at the user block's end), OHDR object-header chunk 0 (its length in
//   its prefix), BTHD v2 B-tree header (fixed length), FRHP fractal-heap header (fixed length
//   without I/O filters), and OCHK, BTLF, BTIN, FHIB, FSHD, FSSE, whose length is found as the
//   shortest one whose lookup3 equals the 4 bytes after it;
//   unchecksummed — GCOL global heap (its length in its header; holds the variable-length
//   strings), TREE v1 B-tree nodes (chunk indexes: the header and the entries in use), HEAP local
//   heaps, SNOD symbol-table nodes (up to the next signature, at most 4096 bytes).
// A checksummed region is used only if the checksum stored in the file verifies, so a wrong
// assumption about a layout drops the region instead of producing files that fail for that reason.
// Header-only: also compiled into the fuzzers (tests/fuzz).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace hmco::testing {

// Bob Jenkins' lookup3 hashlittle with initval 0: H5_checksum_metadata.
inline std::uint32_t lookup3(const std::uint8_t* k, std::size_t length) {
  const auto rot = [](std::uint32_t x, int r) { return (x << r) | (x >> (32 - r)); };
  std::uint32_t a, b, c;
  a = b = c = 0xdeadbeefu + static_cast<std::uint32_t>(length);
  const auto word = [&](std::size_t i) {
    return std::uint32_t{k[i]} | std::uint32_t{k[i + 1]} << 8 | std::uint32_t{k[i + 2]} << 16 |
           std::uint32_t{k[i + 3]} << 24;
  };
  while (length > 12) {
    a += word(0);
    b += word(4);
    c += word(8);
    a -= c; a ^= rot(c, 4);  c += b;
    b -= a; b ^= rot(a, 6);  a += c;
    c -= b; c ^= rot(b, 8);  b += a;
    a -= c; a ^= rot(c, 16); c += b;
    b -= a; b ^= rot(a, 19); a += c;
    c -= b; c ^= rot(b, 4);  b += a;
    length -= 12;
    k += 12;
  }
  if (length == 0) return c;
  std::uint8_t tail[12] = {};
  std::memcpy(tail, k, length);
  k = tail;
  a += word(0);
  b += word(4);
  c += word(8);
  c ^= b; c -= rot(b, 14);
  a ^= c; a -= rot(c, 11);
  b ^= a; b -= rot(a, 25);
  c ^= b; c -= rot(b, 16);
  a ^= c; a -= rot(c, 4);
  b ^= a; b -= rot(a, 14);
  c ^= b; c -= rot(b, 24);
  return c;
}

// One structure: bytes [begin, end) may be changed; if `checksummed`, the lookup3 of [begin, end)
// is stored at `end` (4 bytes, little-endian) and must be recomputed after a change.
struct MetadataRegion {
  std::string kind;  // its signature, e.g. "GCOL", "OHDR"; "SUPER" for the superblock
  std::size_t begin = 0, end = 0;
  bool checksummed = false;
};

namespace detail {

inline std::uint64_t little(const std::vector<std::uint8_t>& b, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = v << 8 | b[at + static_cast<std::size_t>(i)];
  return v;
}

inline bool checksum_holds(const std::vector<std::uint8_t>& b, std::size_t begin, std::size_t end) {
  return end + 4 <= b.size() && lookup3(b.data() + begin, end - begin) == little(b, end, 4);
}

inline std::vector<std::size_t> find_all(const std::vector<std::uint8_t>& b, const char* signature) {
  std::vector<std::size_t> at;
  const std::size_t n = std::strlen(signature);
  const auto same = [](std::uint8_t x, char y) { return x == static_cast<std::uint8_t>(y); };
  for (auto it = b.begin(); (it = std::search(it, b.end(), signature, signature + n, same)) != b.end(); ++it)
    at.push_back(static_cast<std::size_t>(it - b.begin()));
  return at;
}

constexpr std::size_t kMaxSearched = 8192;  // longest checksummed structure looked for by its checksum
constexpr std::size_t kMaxUnchecked = 4096;
constexpr std::size_t kTreeHeader = 24;  // v1 B-tree node: signature, type, level, entries, two sibling addresses
constexpr std::size_t kTreeKey = 48;     // the largest key: chunk size, filter mask, offsets of a rank-4 chunk + 1

}  // namespace detail

// The metadata regions of a result file's bytes (user block included), in file order.
inline std::vector<MetadataRegion> metadata_regions(const std::vector<std::uint8_t>& b) {
  using detail::checksum_holds;
  using detail::little;
  std::vector<MetadataRegion> out;
  const auto add = [&](const std::string& kind, std::size_t begin, std::size_t end, bool checksummed) {
    if (end > begin && end <= b.size() && (!checksummed || checksum_holds(b, begin, end)))
      out.push_back({kind, begin, end, checksummed});
  };
  for (const std::size_t at : detail::find_all(b, "\x89HDF\r\n\x1a\n"))
    if (at + 48 <= b.size() && b[at + 8] == 2) add("SUPER", at, at + 44, true);  // version 2: 48 bytes
  for (const std::size_t at : detail::find_all(b, "OHDR")) {
    if (at + 6 > b.size() || b[at + 4] != 2) continue;
    const std::uint8_t flags = b[at + 5];
    std::size_t prefix = 6 + ((flags & 0x20) ? 16 : 0) + ((flags & 0x10) ? 4 : 0);
    const int size_bytes = 1 << (flags & 3);
    if (at + prefix + static_cast<std::size_t>(size_bytes) > b.size()) continue;
    const std::uint64_t chunk = little(b, at + prefix, size_bytes);
    prefix += static_cast<std::size_t>(size_bytes);
    if (chunk < b.size()) add("OHDR", at, at + prefix + static_cast<std::size_t>(chunk), true);
  }
  for (const std::size_t at : detail::find_all(b, "BTHD")) add("BTHD", at, at + 34, true);
  for (const std::size_t at : detail::find_all(b, "FRHP"))
    if (at + 9 <= b.size() && little(b, at + 7, 2) == 0) add("FRHP", at, at + 142, true);  // no I/O filter
  for (const char* kind : {"OCHK", "BTLF", "BTIN", "FHIB", "FSHD", "FSSE"})
    for (const std::size_t at : detail::find_all(b, kind))
      for (std::size_t end = at + 8; end + 4 <= b.size() && end - at <= detail::kMaxSearched; ++end)
        if (checksum_holds(b, at, end)) {
          add(kind, at, end, true);
          break;
        }
  // Unchecksummed: a global heap collection knows its length; the others end at the next signature.
  std::vector<std::size_t> starts;
  for (const MetadataRegion& r : out) starts.push_back(r.begin);
  for (const char* kind : {"GCOL", "TREE", "HEAP", "SNOD"})
    for (const std::size_t at : detail::find_all(b, kind)) starts.push_back(at);
  std::sort(starts.begin(), starts.end());
  const auto next_start = [&](std::size_t at) {
    const auto it = std::upper_bound(starts.begin(), starts.end(), at);
    return std::min({it == starts.end() ? b.size() : *it, at + detail::kMaxUnchecked, b.size()});
  };
  for (const std::size_t at : detail::find_all(b, "GCOL"))
    if (at + 16 <= b.size()) add("GCOL", at, std::min<std::size_t>(at + little(b, at + 8, 8), b.size()), false);
  for (const char* kind : {"TREE", "HEAP", "SNOD"})
    for (const std::size_t at : detail::find_all(b, kind)) {
      std::size_t end = next_start(at);
      if (std::strcmp(kind, "TREE") == 0 && at + 8 <= b.size())  // the entries in use (a node has room for many)
        end = std::min(end, at + detail::kTreeHeader + little(b, at + 6, 2) * (8 + detail::kTreeKey) +
                                detail::kTreeKey);
      add(kind, at, end, false);
    }
  std::sort(out.begin(), out.end(), [](const MetadataRegion& x, const MetadataRegion& y) { return x.begin < y.begin; });
  return out;
}

// Recomputes the stored lookup3 of every checksummed region (after bytes inside were changed).
inline void fix_checksums(std::vector<std::uint8_t>& b, const std::vector<MetadataRegion>& regions) {
  for (const MetadataRegion& r : regions) {
    if (!r.checksummed || r.end + 4 > b.size()) continue;
    const std::uint32_t c = lookup3(b.data() + r.begin, r.end - r.begin);
    for (int i = 0; i < 4; ++i) b[r.end + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(c >> (8 * i));
  }
}

}  // namespace hmco::testing
