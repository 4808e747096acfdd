#pragma once
// A study's config as a scenario registration reads and completes it, without the engine knowing
// TOML: the config layer (studies/config/toml_values.*) implements this over its parsed tree. Paths
// are user paths ("scenario.screen", "agents.machine.init.kd"); readers are called on keys the
// schema has validated, so a missing key or a wrong type is a programming error (std::logic_error).
// A registration reads its options structs whole, by their descriptions (read); the single-key
// readers serve its study-file rules and derived defaults.
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "engine/options.hpp"

namespace hmco {

class ConfigValues {
 public:
  virtual ~ConfigValues() = default;
  // Every field of `fields` into *options, in engine units (degrees become radians); agents.* keys
  // are read below `agent` ("agents.machine"). An absent optional field keeps its value.
  template <class T>
  void read(const FieldList<T>& fields, T* options, std::string_view agent = {}) const {
    read_fields(fields.fields(), options, agent);
  }
  virtual void read_fields(std::span<const Field> fields, void* options, std::string_view agent) const = 0;

  virtual bool has(std::string_view path) const = 0;
  virtual double number(std::string_view path) const = 0;                   // integer or float
  virtual std::string text(std::string_view path) const = 0;                // a string
  virtual std::vector<double> numbers(std::string_view path) const = 0;     // an array of numbers
  virtual std::vector<std::string> texts(std::string_view path) const = 0;  // an array of strings
  virtual std::string literal(std::string_view path) const = 0;             // the value as TOML text (messages)
  // Derived defaults: `to` gets the value of `from` as written (an integer stays an integer) ...
  virtual void copy(std::string_view from, std::string_view to) = 0;
  // ... or an array of floats.
  virtual void set_numbers(std::string_view path, const std::vector<double>& values) = 0;

  // An enum key by its name table; the schema checked the name.
  template <NamedEnum E>
  E enum_at(std::string_view path) const {
    E value{};
    if (!parse(text(path), &value))
      throw std::logic_error(std::string(path) + ": not an allowed value (internal: not validated)");
    return value;
  }
};

// A rule of the study file broken while a registration builds or checks a cell: the config layer
// reports it as a config error (exit 2) naming `violation.key`.
class OptionError : public std::invalid_argument {
 public:
  explicit OptionError(OptionViolation v) : std::invalid_argument(v.message), violation(std::move(v)) {}
  OptionViolation violation;
};

}  // namespace hmco
