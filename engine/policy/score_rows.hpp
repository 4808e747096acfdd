#pragma once
// Where a lane's per-component arrays (an episode's score z, a loop's sums) may be non-zero, for a
// policy whose H = rows × cols components (row-major) are touched a window at a time (compact rbf
// features, engine/MODEL.md §6.1): per lane and row one column interval [lo, hi), empty when
// lo ≥ hi; outside the intervals the arrays hold +0 exactly. The runner folds, tests and clears
// only inside them, so an episode costs what its windows touched, not O(H) (plus O(rows) to visit
// the intervals). A superset is always allowed: every use is elementwise, so visiting a +0 entry
// or splitting a loop into spans leaves every bit as a loop over all H gives.
#include <algorithm>
#include <cstdint>
#include <vector>

namespace hmco {

class ScoreRows {
 public:
  ScoreRows() = default;
  // Owning its intervals (lanes × rows, lo and hi).
  ScoreRows(int lanes, int rows, int cols)
      : rows_(rows), cols_(cols), own_(2 * static_cast<std::size_t>(lanes) * rows) {
    point_into(own_.data(), lanes);
    for (int l = 0; l < lanes; ++l) clear(l);
  }
  // Over `lo` and `hi` (lanes × rows ints each) that outlive it, e.g. a scenario's LaneState
  // (engine/scenarios/lane_state.hpp) that counts them; nothing touched.
  ScoreRows(int lanes, int rows, int cols, int* lo, int* hi) : rows_(rows), cols_(cols), lo_(lo), hi_(hi) {
    for (int l = 0; l < lanes; ++l) clear(l);
  }
  // A copy owns a copy of the intervals of an owning ScoreRows and shares a view's storage.
  ScoreRows(const ScoreRows& o) : rows_(o.rows_), cols_(o.cols_), own_(o.own_), lo_(o.lo_), hi_(o.hi_) {
    if (!own_.empty()) point_into(own_.data(), static_cast<int>(own_.size() / 2 / rows_));
  }
  ScoreRows(ScoreRows&& o) noexcept = default;  // a vector's move keeps its buffer: lo_, hi_ stay valid
  ScoreRows& operator=(const ScoreRows& o) { return *this = ScoreRows(o); }
  ScoreRows& operator=(ScoreRows&& o) noexcept = default;

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  std::int64_t size() const { return static_cast<std::int64_t>(rows_) * cols_; }

  void clear(int lane) {  // nothing touched
    std::fill_n(lo_ + offset(lane), rows_, cols_);
    std::fill_n(hi_ + offset(lane), rows_, 0);
  }
  void fill(int lane) {  // everything touched
    std::fill_n(lo_ + offset(lane), rows_, 0);
    std::fill_n(hi_ + offset(lane), rows_, cols_);
  }
  // Rows [r0, r0 + m) × columns [c0, c0 + m) touched (an m×m window inside the grid).
  void add_window(int lane, int r0, int c0, int m) {
    int* lo = lo_ + offset(lane);
    int* hi = hi_ + offset(lane);
    for (int r = r0; r < r0 + m; ++r) {
      lo[r] = std::min(lo[r], c0);
      hi[r] = std::max(hi[r], c0 + m);
    }
  }
  // Everything `other` (same shape) marks in its lane `lane` is touched here too.
  void merge(int lane, const ScoreRows& other) {
    int* lo = lo_ + offset(lane);
    int* hi = hi_ + offset(lane);
    const int* olo = other.lo_ + offset(lane);
    const int* ohi = other.hi_ + offset(lane);
    for (int r = 0; r < rows_; ++r) {
      lo[r] = std::min(lo[r], olo[r]);
      hi[r] = std::max(hi[r], ohi[r]);
    }
  }
  // fn(h0, h1) for each non-empty span [h0, h1) of component indices, in increasing order.
  template <class Fn>
  void for_each_span(int lane, Fn&& fn) const {
    const int* lo = lo_ + offset(lane);
    const int* hi = hi_ + offset(lane);
    for (int r = 0; r < rows_; ++r)
      if (lo[r] < hi[r]) fn(r * cols_ + lo[r], r * cols_ + hi[r]);
  }
  // Components inside the lane's spans.
  std::int64_t count(int lane) const {
    std::int64_t c = 0;
    for_each_span(lane, [&c](int h0, int h1) { c += h1 - h0; });
    return c;
  }

 private:
  std::size_t offset(int lane) const { return static_cast<std::size_t>(lane) * rows_; }
  void point_into(int* p, int lanes) {
    lo_ = p;
    hi_ = p + static_cast<std::size_t>(lanes) * rows_;
  }
  int rows_ = 0, cols_ = 0;
  std::vector<int> own_;            // the owning form's storage: lo then hi
  int* lo_ = nullptr;               // (lanes × rows)
  int* hi_ = nullptr;
};

}  // namespace hmco
