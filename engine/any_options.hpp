#pragma once
// The boxes for a scenario's own options structs (CellOptions::registered): every scenario, the
// built-ins too, keeps its structs here, one box per type (its [scenario] options, its adapting
// human's), and its Scenario reads them back with get<T>(). Boxes are shared and immutable, so
// copying a cell is cheap and lanes may read it from any thread; edit<T>() copies a shared box
// before changing it (setup only, never while lanes read the cell).
//
// A struct that has no box reads as absent (get<T>() is nullptr); registered_group reads it as T{}
// (engine/option_groups.hpp), and equality agrees: a box holding T{} equals no box, so a cell built
// from a study file equals one built in code that states only what differs from the defaults.
#include <memory>
#include <typeinfo>
#include <utility>
#include <vector>

namespace hmco {

class AnyOptions {
 public:
  AnyOptions() = default;
  template <class T>
  explicit AnyOptions(T value) {
    set(std::move(value));
  }

  // The box of type T, or nullptr when there is none.
  template <class T>
  const T* get() const {
    for (const auto& box : boxes_)
      if (const auto* held = as<T>(box.get())) return &held->value;
    return nullptr;
  }
  // Stores `value` as the box of type T (replacing the one there was).
  template <class T>
  void set(T value) {
    edit<T>() = std::move(value);
  }
  // The box of type T to change in place (T{} when there was none).
  template <class T>
  T& edit() {
    for (auto& box : boxes_) {
      if (auto* held = as<T>(box.get())) {
        if (box.use_count() != 1) {
          auto copy = std::make_shared<Held<T>>(held->value);
          held = copy.get();
          box = std::move(copy);
        }
        return held->value;
      }
    }
    auto box = std::make_shared<Held<T>>(T{});
    T& value = box->value;
    boxes_.push_back(std::move(box));
    return value;
  }
  bool empty() const { return boxes_.empty(); }

  bool operator==(const AnyOptions& other) const { return covers(other) && other.covers(*this); }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual const std::type_info& type() const = 0;
    virtual bool equals(const Base& other) const = 0;
    virtual bool is_default() const = 0;
  };
  template <class T>
  struct Held final : Base {
    explicit Held(T v) : value(std::move(v)) {}
    const std::type_info& type() const override { return typeid(T); }
    bool equals(const Base& other) const override {
      const auto* o = dynamic_cast<const Held*>(&other);
      return o && o->value == value;
    }
    bool is_default() const override { return value == T{}; }
    T value;
  };

  // The box as Held<T>, or nullptr. Held is final, so comparing the dynamic type is what
  // dynamic_cast would conclude, without its hierarchy walk (a scenario reads its options at
  // every episode start).
  template <class T>
  static const Held<T>* as(const Base* box) {
    return typeid(*box) == typeid(Held<T>) ? static_cast<const Held<T>*>(box) : nullptr;
  }
  template <class T>
  static Held<T>* as(Base* box) {
    return typeid(*box) == typeid(Held<T>) ? static_cast<Held<T>*>(box) : nullptr;
  }

  // Every box of this one equals other's box of its type, or T{} when other has none.
  bool covers(const AnyOptions& other) const {
    for (const auto& box : boxes_) {
      const Base* match = nullptr;
      for (const auto& o : other.boxes_)
        if (o->type() == box->type()) match = o.get();
      if (match ? !box->equals(*match) : !box->is_default()) return false;
    }
    return true;
  }

  std::vector<std::shared_ptr<Base>> boxes_;
};

}  // namespace hmco
