#include "studies/config/toml_fields.hpp"

#include <stdexcept>

#include "studies/config/config_tree.hpp"
#include "studies/config/value_check.hpp"

namespace hmco::config {

namespace {

[[noreturn]] void internal(const Field& f, const char* what) {
  throw std::logic_error(std::string(f.key) + ": " + what + " (internal: not validated)");
}

double engine_number(const Field& f, const toml::node& v) {
  if (!v.is_number()) internal(f, "not a number");
  const double k = f.to_engine();
  return k == 1.0 ? number_of(v) : number_of(v) * k;
}

}  // namespace

FieldValue field_value(const Field& f, const toml::node& v) {
  switch (f.type) {
    case FieldType::kFloat: return engine_number(f, v);
    case FieldType::kInt:
      if (!v.is_integer()) internal(f, "not an integer");
      return v.as_integer()->get();
    case FieldType::kBool:
      if (!v.is_boolean()) internal(f, "not a boolean");
      return v.as_boolean()->get();
    case FieldType::kEnum: {
      const EnumChoice* c = v.is_string() ? f.find_choice(v.as_string()->get()) : nullptr;
      if (!c) internal(f, "not an allowed value");
      return c->value;
    }
    case FieldType::kName:
    case FieldType::kFileName:
    case FieldType::kText:
      if (!v.is_string()) internal(f, "not a string");
      return v.as_string()->get();
    case FieldType::kNumberPair: {
      const toml::array* a = v.as_array();
      if (!a || a->size() != 2) internal(f, "not a pair");
      return std::array<double, 2>{engine_number(f, *a->get(0)), engine_number(f, *a->get(1))};
    }
    case FieldType::kNameList: {
      const toml::array* a = v.as_array();
      if (!a) internal(f, "not an array");
      std::vector<std::string> names;
      for (const toml::node& e : *a) {
        if (!e.is_string()) internal(f, "not an array of strings");
        names.push_back(e.as_string()->get());
      }
      return names;
    }
  }
  internal(f, "an unknown type");
}

toml::table toml_value(const Field& f, const FieldValue& value) {
  toml::table t;
  switch (f.type) {
    case FieldType::kFloat: t.insert_or_assign("v", f.to_config(field_number(value))); break;
    case FieldType::kInt: {  // an int64 as it is (seeds up to 2^63 − 1); a double member's integer value
      const std::int64_t* i = std::get_if<std::int64_t>(&value);
      t.insert_or_assign("v", i ? *i : static_cast<std::int64_t>(std::get<double>(value)));
      break;
    }
    case FieldType::kBool: t.insert_or_assign("v", std::get<bool>(value)); break;
    case FieldType::kEnum: t.insert_or_assign("v", std::string(f.name_of(std::get<std::int64_t>(value)))); break;
    case FieldType::kName:
    case FieldType::kFileName:
    case FieldType::kText: t.insert_or_assign("v", std::get<std::string>(value)); break;
    case FieldType::kNumberPair: {
      const std::array<double, 2>& p = std::get<std::array<double, 2>>(value);
      toml::array a;
      a.push_back(f.to_config(p[0]));
      a.push_back(f.to_config(p[1]));
      t.insert_or_assign("v", std::move(a));
      break;
    }
    case FieldType::kNameList: {
      toml::array a;
      for (const std::string& name : std::get<std::vector<std::string>>(value)) a.push_back(name);
      t.insert_or_assign("v", std::move(a));
      break;
    }
  }
  return t;
}

std::string user_path(const Field& f, std::string_view agent) {
  if (f.key.rfind("agents.*.", 0) != 0) return std::string(f.key);
  return std::string(agent) + std::string(f.key.substr(8));
}

void read_fields(const toml::table& root, std::span<const Field> fields, std::string_view agent, void* options) {
  for (const Field& f : fields) {
    const std::string path = user_path(f, agent);
    const toml::node* v = node_at(root, path);
    if (!v) {
      if (f.optional) continue;
      throw std::logic_error(path + " is missing (internal: defaults not filled)");
    }
    if (!f.set(options, field_value(f, *v))) internal(f, "refused by its member");
  }
}

void write_fields(toml::table& root, std::span<const Field> fields, std::string_view agent, const void* options) {
  for (const Field& f : fields) {
    const toml::table value = toml_value(f, f.get(options));
    set_at(root, user_path(f, agent), *value.get("v"));
  }
}

}  // namespace hmco::config
