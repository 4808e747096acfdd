#pragma once
// A scenario's per-lane state as one table: each array is declared once, as a member
//
//   hmco::LaneState table;                                         // declared before the arrays
//   hmco::LaneArray<double> angle{table, "angle"};                 // one double per lane, 0
//   hmco::LaneArray<double> inertia{table, "inertia", 1, 1.0};     // initial value 1
//   hmco::LaneArray<double> history{table, "history", kHistory};   // kHistory doubles per lane
//
// with its name, element type, elements per lane (any expression of the options, 0 = not
// allocated: data() is null) and initial value. From that one list, table.allocate(lanes) makes
// the storage (one 64-byte-aligned allocation per array, filled with its initial value), each
// array's data() is the pointer a kernel takes, and table.memory() is what `hmco plan`'s memory
// bound sums (ScenarioRegistration::memory, studies/cli/resource_bounds.cpp): lanes·lane_bytes per
// array, plus at most lane_multiple − 1 lanes of a packed layout — the bytes allocate() requests,
// which tests/scenarios/test_lane_state.cpp checks for every registered scenario.
//
// Keep the declarations in a struct of their own that is built from the study's first cell (the
// built-ins' <name>_state.hpp), so that the registration's memory() builds the same table without
// a block of lanes: lane_state_memory<State, Scenario> does exactly that.
#include <stdlib.h>  // posix_memalign

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <string_view>
#include <type_traits>
#include <vector>

#include "engine/options.hpp"

namespace hmco {

// One allocation sized by the lane count: lanes·lane_bytes + block_bytes bytes.
struct LaneAllocation {
  std::int64_t lane_bytes = 0;   // bytes per lane
  std::int64_t block_bytes = 0;  // bytes per block beyond them (a layout that rounds the lanes up)
};

// Heap a scenario object allocates over a block of lanes, for `hmco plan`'s memory bound
// (studies/cli/resource_bounds.cpp adds each allocation's malloc overhead).
struct ScenarioMemory {
  std::vector<LaneAllocation> lane_arrays;      // the arrays sized by the lane count (LaneState::memory)
  std::int64_t block_bytes = 0;                 // one allocation: the object itself (sizeof)
  std::vector<std::int64_t> block_allocations;  // further allocations of fixed size, each its own
};

class LaneState;

// What every LaneArray is to its table.
class LaneArrayBase {
 public:
  LaneArrayBase(const LaneArrayBase&) = delete;
  LaneArrayBase& operator=(const LaneArrayBase&) = delete;

  std::string_view name() const { return name_; }
  std::int64_t per_lane() const { return per_lane_; }         // elements per lane
  std::int64_t element_bytes() const { return element_bytes_; }
  int lane_multiple() const { return lane_multiple_; }
  // Elements allocate(lanes) gives it: per_lane × lanes rounded up to lane_multiple.
  std::int64_t elements(std::int64_t lanes) const {
    return per_lane_ * ((lanes + lane_multiple_ - 1) / lane_multiple_ * lane_multiple_);
  }
  std::int64_t size() const { return size_; }                 // elements allocated

 protected:
  LaneArrayBase(LaneState& table, std::string_view name, std::int64_t per_lane, std::int64_t element_bytes,
                int lane_multiple);
  ~LaneArrayBase() = default;
  void* storage() const { return storage_.get(); }

 private:
  friend class LaneState;
  virtual void fill(void* p, std::int64_t n) const = 0;  // the initial value into n elements
  void allocate(std::int64_t lanes);

  struct Free {
    void operator()(void* p) const { std::free(p); }
  };
  std::string_view name_;
  std::int64_t per_lane_ = 0, element_bytes_ = 0, size_ = 0;
  int lane_multiple_ = 1;
  std::unique_ptr<void, Free> storage_;
  LaneArrayBase* next_ = nullptr;  // the table's next array
};

// The table: the arrays in declaration order, linked through themselves (it allocates nothing of
// its own, so its count is all the heap it takes). Neither copied nor moved (the arrays point to it).
class LaneState {
 public:
  LaneState() = default;
  LaneState(const LaneState&) = delete;
  LaneState& operator=(const LaneState&) = delete;

  // Allocates every array for `lanes` lanes, once.
  void allocate(int lanes) {
    for (LaneArrayBase* a = first_; a != nullptr; a = a->next_) a->allocate(lanes);
  }
  // One entry per array that allocates (per_lane > 0), for hmco plan's bound.
  std::vector<LaneAllocation> memory() const {
    std::vector<LaneAllocation> out;
    for (const LaneArrayBase* a : arrays())
      if (a->per_lane() > 0)
        out.push_back({a->per_lane() * a->element_bytes(), a->per_lane() * a->element_bytes() * (a->lane_multiple() - 1)});
    return out;
  }
  // Bytes allocate(lanes) requests, and bytes it did request.
  std::int64_t bytes(std::int64_t lanes) const {
    std::int64_t b = 0;
    for (const LaneArrayBase* a : arrays()) b += a->elements(lanes) * a->element_bytes();
    return b;
  }
  std::int64_t allocated_bytes() const {
    std::int64_t b = 0;
    for (const LaneArrayBase* a : arrays()) b += a->size() * a->element_bytes();
    return b;
  }
  std::vector<const LaneArrayBase*> arrays() const {
    std::vector<const LaneArrayBase*> out;
    for (const LaneArrayBase* a = first_; a != nullptr; a = a->next_) out.push_back(a);
    return out;
  }

 private:
  friend class LaneArrayBase;
  LaneArrayBase* first_ = nullptr;
  LaneArrayBase* last_ = nullptr;
};

inline LaneArrayBase::LaneArrayBase(LaneState& table, std::string_view name, std::int64_t per_lane,
                                    std::int64_t element_bytes, int lane_multiple)
    : name_(name), per_lane_(std::max<std::int64_t>(per_lane, 0)), element_bytes_(element_bytes),
      lane_multiple_(std::max(lane_multiple, 1)) {
  (table.last_ != nullptr ? table.last_->next_ : table.first_) = this;
  table.last_ = this;
}

inline void LaneArrayBase::allocate(std::int64_t lanes) {
  if (storage_) return;  // once
  const std::int64_t n = elements(lanes);
  if (n <= 0) return;
  // 64-byte aligned: every array starts on a cache line, whatever the order and sizes of the
  // allocations before it (measured: arrays at malloc's 16-byte alignment made the rotation bench's
  // env-step 2% slower than this). posix_memalign needs no size rounding.
  void* p = nullptr;
  if (posix_memalign(&p, 64, static_cast<std::size_t>(n * element_bytes_)) != 0) throw std::bad_alloc();
  storage_.reset(p);
  size_ = n;
  fill(p, n);
}

// `per_lane` elements of T per lane (lane-major: lane l's are [l·per_lane, (l + 1)·per_lane); a
// scenario may lay them out otherwise, e.g. agent-major, within the same elements). `lane_multiple`:
// the lanes rounded up to a multiple (a layout packed in chunks of lanes).
template <class T>
class LaneArray final : public LaneArrayBase {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  LaneArray(LaneState& table, std::string_view name, std::int64_t per_lane = 1, T init = T{}, int lane_multiple = 1)
      : LaneArrayBase(table, name, per_lane, sizeof(T), lane_multiple), init_(init) {}

  T* data() { return static_cast<T*>(storage()); }
  const T* data() const { return static_cast<const T*>(storage()); }
  T& operator[](std::int64_t i) { return data()[i]; }
  const T& operator[](std::int64_t i) const { return data()[i]; }
  // Lane l's elements in the lane-major layout.
  T* row(std::int64_t lane) { return data() + lane * per_lane(); }
  const T* row(std::int64_t lane) const { return data() + lane * per_lane(); }

 private:
  void fill(void* p, std::int64_t n) const override { std::fill_n(static_cast<T*>(p), n, init_); }
  T init_;
};

// A registration's memory(): the table of State (built from the study's first cell, as the
// scenario builds it) and the scenario object itself.
template <class State, class ScenarioClass>
ScenarioMemory lane_state_memory(const CellOptions& first) {
  const State state(first);
  ScenarioMemory m;
  m.lane_arrays = state.table.memory();
  m.block_bytes = sizeof(ScenarioClass);
  return m;
}

}  // namespace hmco
