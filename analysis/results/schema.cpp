#include "analysis/results/schema.hpp"

#include <algorithm>

namespace hmco::results {

// run_variable() indexes the table by id, so the table must list the ids in order.
static constexpr bool table_ordered_by_id() {
  for (std::size_t i = 0; i < kRunVariables.size(); ++i)
    if (static_cast<std::size_t>(kRunVariables[i].id) != i) return false;
  return true;
}
static_assert(table_ordered_by_id(), "kRunVariables must be ordered by RunVar");

const RunVariable& run_variable(RunVar id) {
  const auto i = static_cast<std::size_t>(id);
  return kRunVariables[i];
}

std::vector<std::uint64_t> chunk_shape(const std::vector<std::uint64_t>& dims, std::size_t element_bytes) {
  std::vector<std::uint64_t> chunk = dims;
  const auto bytes = [&] {
    std::uint64_t b = element_bytes;
    for (std::uint64_t c : chunk) b *= c;
    return b;
  };
  const std::uint64_t cap = static_cast<std::uint64_t>(kChunkBytes);
  chunk[0] = std::min<std::uint64_t>(dims[0], static_cast<std::uint64_t>(kMaxRunsPerChunk));
  std::uint64_t row_bytes = element_bytes;
  for (std::size_t d = 1; d < dims.size(); ++d) row_bytes *= dims[d];
  chunk[0] = std::clamp<std::uint64_t>(cap / std::max<std::uint64_t>(row_bytes, 1), 1, chunk[0]);
  // A single run larger than the cap: shrink the following dimensions, leading one first.
  for (std::size_t d = 1; d < chunk.size() && bytes() > cap; ++d) {
    const std::uint64_t rest = bytes() / chunk[d];
    chunk[d] = std::max<std::uint64_t>(1, cap / std::max<std::uint64_t>(rest, 1));
  }
  return chunk;
}

}  // namespace hmco::results
