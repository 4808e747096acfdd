#include "engine/fields.hpp"

#include <bit>
#include <charconv>
#include <deque>

namespace hmco {

// Bounds as people write them: 100000 not 1e+05, 1e12 not 1000000000000.
std::string bound_text(double v) {
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  if (v == std::floor(v) && std::fabs(v) < 1e6) return std::to_string(static_cast<long long>(v));
  const double e = std::log10(std::fabs(v));
  if (e == std::floor(e) && e >= 6) return std::string(v < 0 ? "-" : "") + "1e" + std::to_string(static_cast<int>(e));
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string interval_text(const Interval& r) {
  // An infinite end is never included, whatever the flag says.
  return std::string(r.lo_open || std::isinf(r.lo) ? "(" : "[") + bound_text(r.lo) + ", " + bound_text(r.hi) +
         (r.hi_open || std::isinf(r.hi) ? ")" : "]");
}

std::string float_literal(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string_view intern(std::string text) {
  static std::deque<std::string> pool;  // a deque never moves its elements
  return pool.emplace_back(std::move(text));
}

double field_number(const FieldValue& value) {
  if (const double* d = std::get_if<double>(&value)) return *d;
  if (const std::int64_t* i = std::get_if<std::int64_t>(&value)) return static_cast<double>(*i);
  return std::numeric_limits<double>::quiet_NaN();
}

// Degrees: engine / k is within an ulp or two of the value a study file wrote; of the neighbours
// that give `engine` back bit for bit, the shortest text is the one people wrote (50, not
// 50.000000000000007), the nearest to engine / k on a tie.
double Field::to_config(double engine) const {
  const double k = to_engine();
  const double guess = engine / k;
  if (k == 1.0 || !std::isfinite(guess)) return guess;
  const auto gives_back = [&](double x) { return std::bit_cast<std::uint64_t>(x * k) == std::bit_cast<std::uint64_t>(engine); };
  double best = guess;
  std::size_t best_length = gives_back(guess) ? float_literal(guess).size() : std::numeric_limits<std::size_t>::max();
  double down = guess, up = guess;
  for (int i = 0; i < 4; ++i) {
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    for (double x : {down, up}) {
      if (!gives_back(x)) continue;
      const std::size_t length = float_literal(x).size();
      if (length < best_length) best = x, best_length = length;
    }
  }
  return best;
}

bool Field::allows(std::int64_t value) const {
  for (const EnumChoice& c : allowed)
    if (c.value == value) return true;
  return false;
}

std::string_view Field::name_of(std::int64_t value) const {
  for (const EnumChoice& c : names)
    if (c.value == value) return c.name;
  return {};
}

const EnumChoice* Field::find_choice(std::string_view name) const {
  for (const EnumChoice& c : allowed)
    if (c.name == name) return &c;
  return nullptr;
}

}  // namespace hmco
