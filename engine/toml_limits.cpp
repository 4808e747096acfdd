#include "engine/toml_limits.hpp"

#include <algorithm>

namespace hmco {

namespace {

// Each skip_* starts at the opening quote(s) and returns the index just past the closing ones. A
// single-line string cut by a newline or the end of the text stops before the newline (toml++ will
// report the error there); nothing is ever visited twice.
std::size_t skip_basic(std::string_view t, std::size_t i) {
  for (std::size_t j = i + 1; j < t.size(); ++j) {
    if (t[j] == '\\') {
      if (j + 1 < t.size() && t[j + 1] != '\n') ++j;
    } else if (t[j] == '"') {
      return j + 1;
    } else if (t[j] == '\n') {
      return j;
    }
  }
  return t.size();
}

std::size_t skip_literal(std::string_view t, std::size_t i) {
  for (std::size_t j = i + 1; j < t.size(); ++j) {
    if (t[j] == '\'') return j + 1;
    if (t[j] == '\n') return j;
  }
  return t.size();
}

bool triple(std::string_view t, std::size_t i, char q) {
  return i + 2 < t.size() && t[i] == q && t[i + 1] == q && t[i + 2] == q;
}

// """…""" (escapes) or '''…''' (none). Up to two quotes right before the closing three belong to
// the content ("""a""""" is a""), so after the first closing triple up to two more are taken.
std::size_t skip_multiline(std::string_view t, std::size_t i, char q) {
  std::size_t j = i + 3;
  while (j < t.size()) {
    if (q == '"' && t[j] == '\\') {
      j += 2;
    } else if (triple(t, j, q)) {
      j += 3;
      for (int extra = 0; extra < 2 && j < t.size() && t[j] == q; ++extra) ++j;
      return j;
    } else {
      ++j;
    }
  }
  return t.size();
}

std::size_t skip_comment(std::string_view t, std::size_t i) {
  const std::size_t nl = t.find('\n', i);
  return nl == std::string_view::npos ? t.size() : nl;
}

std::size_t line_of(std::string_view t, std::size_t pos) {
  return 1 + static_cast<std::size_t>(std::count(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

}  // namespace

TomlScan scan_toml(std::string_view t) {
  TomlScan scan;
  if (t.size() > kMaxTomlBytes) {
    scan.error = "text is " + std::to_string(t.size()) + " bytes, at most " + std::to_string(kMaxTomlBytes) +
                 " (16 MiB) allowed";
    return scan;
  }
  // kLineStart: top level, start of a line (a table header, a key or nothing). kKey: reading a key
  // (top level, table header or inside an inline table). kValue: after '=' or inside an array.
  enum class Mode { kLineStart, kKey, kValue };
  Mode mode = Mode::kLineStart;
  char open[kMaxNesting];  // '[' or '{' of each open array / inline table; never more than the limit
  std::size_t depth = 0;
  bool header = false, array_header = false;  // the key being read is a [table] / [[array]] header
  std::size_t parts = 0, key_start = 0;
  bool key_started = false;

  const auto begin_key = [&](bool is_header) {
    mode = Mode::kKey;
    header = is_header;
    parts = 1;
    key_started = false;
  };
  // False (and scan.error set) when the key just read has too many parts.
  const auto end_key = [&]() {
    if (parts <= kMaxKeyParts) return true;
    scan.error = "key has " + std::to_string(parts) + " dotted parts, at most " + std::to_string(kMaxKeyParts) +
                 " allowed";
    scan.line = line_of(t, key_start);
    return false;
  };
  const auto note_comment = [&](std::size_t i) { scan.first_comment = std::min(scan.first_comment, i); };

  std::size_t i = t.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // UTF-8 byte-order mark
  while (i < t.size()) {
    const char c = t[i];
    switch (mode) {
      case Mode::kLineStart:
        if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
          ++i;
        } else if (c == '#') {
          note_comment(i);
          i = skip_comment(t, i);
        } else if (c == '[') {
          array_header = i + 1 < t.size() && t[i + 1] == '[';
          i += array_header ? 2 : 1;
          begin_key(true);
        } else {
          begin_key(false);  // the character is read again as the key's first
        }
        break;

      case Mode::kKey:
        if (c == ' ' || c == '\t' || c == '\r') {
          ++i;
          break;
        }
        if (c == '\n' || c == '#') {
          if (depth == 0) {  // a key cut by the end of its line: toml++ reports it
            if (!end_key()) return scan;
            mode = Mode::kLineStart;
          }
          if (c == '#') {
            note_comment(i);
            i = skip_comment(t, i);
          } else {
            ++i;
          }
          break;
        }
        if (!key_started) {
          key_started = true;
          key_start = i;
        }
        if (c == '"') {
          i = skip_basic(t, i);
        } else if (c == '\'') {
          i = skip_literal(t, i);
        } else if (c == '.') {
          ++parts;
          ++i;
        } else if (c == '=' && !header) {
          if (!end_key()) return scan;
          mode = Mode::kValue;
          ++i;
        } else if (c == ']' && header) {
          if (!end_key()) return scan;
          i += array_header && i + 1 < t.size() && t[i + 1] == ']' ? 2 : 1;
          mode = Mode::kValue;  // rest of the header line: only a comment is valid
        } else if (c == '}' && !header && depth > 0 && open[depth - 1] == '{') {
          if (!end_key()) return scan;  // `{}` or a trailing comma
          --depth;
          mode = Mode::kValue;
          ++i;
        } else {
          ++i;  // a bare-key character (or one toml++ will reject)
        }
        break;

      case Mode::kValue:
        if (c == '\n') {
          if (depth == 0) mode = Mode::kLineStart;
          ++i;
        } else if (c == '#') {
          note_comment(i);
          i = skip_comment(t, i);
        } else if (c == '"') {
          i = triple(t, i, '"') ? skip_multiline(t, i, '"') : skip_basic(t, i);
        } else if (c == '\'') {
          i = triple(t, i, '\'') ? skip_multiline(t, i, '\'') : skip_literal(t, i);
        } else if (c == '[' || c == '{') {
          if (depth == kMaxNesting) {
            scan.error = "arrays / inline tables nested " + std::to_string(kMaxNesting + 1) + " deep, at most " +
                         std::to_string(kMaxNesting) + " allowed";
            scan.line = line_of(t, i);
            return scan;
          }
          open[depth++] = c;
          ++i;
          if (c == '{') begin_key(false);
        } else if ((c == ']' || c == '}') && depth > 0 && open[depth - 1] == (c == ']' ? '[' : '{')) {
          --depth;
          ++i;
        } else if (c == ',' && depth > 0 && open[depth - 1] == '{') {
          begin_key(false);
          ++i;
        } else {
          ++i;  // numbers, booleans, dates, separators
        }
        break;
    }
  }
  if (mode == Mode::kKey) end_key();
  return scan;
}

std::string toml_limit_message(const TomlScan& scan, std::string_view source) {
  if (scan.error.empty()) return {};
  std::string out(source);
  if (scan.line > 0) {
    out += ':';  // appended piecewise: `":" + std::to_string(…)` trips GCC 12's false -Wrestrict
    out += std::to_string(scan.line);
  }
  out += ": ";
  return out + scan.error;
}

}  // namespace hmco
