#pragma once
// A bounded queue of finished runs from the engine's worker threads to the single writer thread.
// Bounded so that a slow disk slows the engine instead of growing memory without limit.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>

#include "engine/study.hpp"

namespace hmco::cli {

class RecordQueue {
 public:
  explicit RecordQueue(std::size_t capacity) : capacity_(capacity) {}

  // Blocks while full; after close() the record is discarded (the writer has given up).
  void push(RunRecord&& rec) {
    std::unique_lock<std::mutex> lock(mutex_);
    not_full_.wait(lock, [&] { return items_.size() < capacity_ || closed_; });
    if (closed_) return;
    items_.push_back(std::move(rec));
    not_empty_.notify_one();
  }

  // Waits up to `timeout` for a record; false on timeout or when closed and drained.
  bool pop_for(RunRecord* out, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!not_empty_.wait_for(lock, timeout, [&] { return !items_.empty() || producers_done_; })) return false;
    if (items_.empty()) return false;
    *out = std::move(items_.front());
    items_.pop_front();
    not_full_.notify_one();
    return true;
  }

  // The engine has finished producing.
  void producers_done() {
    std::lock_guard<std::mutex> lock(mutex_);
    producers_done_ = true;
    not_empty_.notify_all();
  }
  bool drained() {
    std::lock_guard<std::mutex> lock(mutex_);
    return producers_done_ && items_.empty();
  }
  // The consumer stops: wake and release blocked producers.
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    items_.clear();
    not_full_.notify_all();
  }

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable not_full_, not_empty_;
  std::deque<RunRecord> items_;
  bool producers_done_ = false;
  bool closed_ = false;
};

}  // namespace hmco::cli
