#pragma once
// A copyable, comparable box for the options of a scenario that is registered outside
// engine/options.hpp (tests/scenarios, embedding code): its registration builds a value of its own
// options type and its Scenario reads it back with get<T>(). Shared and immutable, so copying a cell
// is cheap and lanes may read it from any thread.
#include <memory>
#include <utility>

namespace hmco {

class AnyOptions {
 public:
  AnyOptions() = default;
  template <class T>
  explicit AnyOptions(T value) : held_(std::make_shared<const Held<T>>(std::move(value))) {}

  // The boxed value, or nullptr when the box is empty or holds another type.
  template <class T>
  const T* get() const {
    const auto* held = dynamic_cast<const Held<T>*>(held_.get());
    return held ? &held->value : nullptr;
  }
  bool empty() const { return !held_; }

  bool operator==(const AnyOptions& other) const {
    if (!held_ || !other.held_) return !held_ && !other.held_;
    return held_->equals(*other.held_);
  }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual bool equals(const Base& other) const = 0;
  };
  template <class T>
  struct Held final : Base {
    explicit Held(T v) : value(std::move(v)) {}
    bool equals(const Base& other) const override {
      const auto* o = dynamic_cast<const Held*>(&other);
      return o && o->value == value;
    }
    T value;
  };
  std::shared_ptr<const Base> held_;
};

}  // namespace hmco
