// Hostile study text and overrides: the pre-parse scan (toml_limits.hpp) bounds key parts, nesting
// and size before toml++ sees the text (a 50 000-part dotted key used to overflow its stack); --set
// is exactly one key = one value; study.name is a plain file name; the CLI number parsers are
// strict. Every rejection is a ConfigError (or a message) naming the key or option and the limit.
#include <gtest/gtest.h>

#include <cfloat>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>

#include <toml++/toml.h>

#include "studies/config/cli_numbers.hpp"
#include "studies/config/key_schema.hpp"
#include "engine/toml_limits.hpp"
#include "study_test_util.hpp"
#include "tests/test_paths.hpp"

namespace hmco::config::testing {
namespace {

std::string dotted(std::size_t parts, const std::string& part = "a") {
  std::string key = part;
  for (std::size_t i = 1; i < parts; ++i) key += "." + part;
  return key;
}

std::string nested_arrays(std::size_t depth) { return std::string(depth, '[') + "1" + std::string(depth, ']'); }

std::string error_of(std::string_view text) { return scan_toml(text).error; }

std::string config_error(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load(text, sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// --- the scanner ------------------------------------------------------------------------------

TEST(TomlLimits, KeyPartsUpToTheLimit) {
  EXPECT_EQ(error_of(dotted(16) + " = 1\n"), "");
  EXPECT_EQ(error_of(dotted(17) + " = 1\n"), "key has 17 dotted parts, at most 16 allowed");
  EXPECT_EQ(error_of("x = 1\n" + dotted(50000) + " = 1\n"), "key has 50000 dotted parts, at most 16 allowed");
  EXPECT_EQ(scan_toml("x = 1\n\n" + dotted(50000) + " = 1\n").line, 3u);
  EXPECT_EQ(error_of(dotted(16, "a ") + " = 1\n"), "");  // spaces around dots are allowed in TOML
  EXPECT_NE(error_of(dotted(17, " a ") + " = 1\n"), "");
}

TEST(TomlLimits, EveryPlaceAKeyStands) {
  EXPECT_NE(error_of("[" + dotted(17) + "]\n"), "");                    // table header
  EXPECT_NE(error_of("[[" + dotted(17) + "]]\n"), "");                  // array-of-tables header
  EXPECT_NE(error_of("x = { " + dotted(17) + " = 1 }\n"), "");          // inline table
  EXPECT_NE(error_of("x = { a = 1, " + dotted(17) + " = 1 }\n"), "");   // after a comma
  EXPECT_NE(error_of("x = [{ y = { " + dotted(17) + " = 1 } }]\n"), "");  // inline table inside values
  EXPECT_NE(error_of("x = 1\n  " + dotted(17) + " = 1"), "");           // indented, at the end of the text
  EXPECT_NE(error_of("[a]\r\n" + dotted(17) + " = 1\r\n"), "");        // CRLF
  EXPECT_NE(error_of("\xEF\xBB\xBF" + dotted(17) + " = 1\n"), "");     // after a byte-order mark
  EXPECT_EQ(error_of("[" + dotted(16) + "]\n" + dotted(16) + " = { " + dotted(16) + " = 1 }\n"), "");
}

TEST(TomlLimits, QuotedPartsCountAsOne) {
  const std::string quoted_dots = "\"" + dotted(100) + "\"";
  EXPECT_EQ(error_of(quoted_dots + " = 1\n"), "");
  EXPECT_EQ(error_of("'" + dotted(100) + "'.b = 1\n"), "");
  EXPECT_EQ(error_of("[sweep]\n\"" + dotted(40) + "\" = [1]\n"), "");
  EXPECT_EQ(error_of("\"a\\\".b\"." + dotted(15) + " = 1\n"), "");  // escaped quote inside a quoted part
  EXPECT_NE(error_of(quoted_dots + "." + dotted(16) + " = 1\n"), "");
}

TEST(TomlLimits, DotsAndBracketsInStringsCommentsAndValuesDoNotCount) {
  const std::string many_dots = dotted(200);
  const std::string brackets = std::string(100, '[') + std::string(100, '{');
  for (const std::string& value : std::vector<std::string>{"\"" + many_dots + brackets + "\"", "'" + many_dots + brackets + "'", "\"\"\"\n" + many_dots + "\n" + brackets + "\n\"\"\"",
        "'''\n" + many_dots + brackets + "\n'''", "1.5", "[1.5, 2.5, 3.5]", "1979-05-27T07:32:00.999Z"}) {
    EXPECT_EQ(error_of("x = " + value + "\n"), "") << value;
  }
  EXPECT_EQ(error_of("# " + many_dots + brackets + "\nx = 1 # " + many_dots + brackets + "\n"), "");
  EXPECT_EQ(error_of("x = [ # " + brackets + "\n 1, # " + many_dots + "\n]\n"), "");
}

// The scanner must stay in step with the text: a quote of the other kind, an escaped quote, extra
// quotes before a multi-line closing delimiter, or a header-looking line inside a multi-line
// string must not hide (or invent) the key that follows.
TEST(TomlLimits, StringsDoNotDesynchroniseTheScan) {
  const std::string deep = dotted(17) + " = 1\n";
  for (const std::string& before :
       {std::string("x = 'a\"b'\n"), std::string("x = \"it's\"\n"), std::string("x = \"a\\\"b\"\n"),
        std::string("x = \"a\\\\\"\n"), std::string("x = \"\"\"a\"\"\"\"\"\n"), std::string("x = '''a'''''\n"),
        std::string("x = \"\"\"a\\\"\"\"\"\n"), std::string("x = \"\"\"\nline \" one\n\"\" two\"\"\"\n"),
        std::string("x = [\"]\", ']', \"[\"]\n"), std::string("x = { a = \"}\" }\n"),
        std::string("x = \"\"\n"), std::string("x = ''\n")}) {
    EXPECT_NE(error_of(before + deep), "") << before;
  }
  EXPECT_EQ(error_of("x = \"\"\"\n[" + dotted(17) + "]\n" + dotted(17) + " = 1\n\"\"\"\n"), "");
  EXPECT_EQ(error_of("x = '''\n[" + dotted(17) + "]\n'''\n"), "");
}

TEST(TomlLimits, NestingUpToTheLimit) {
  EXPECT_EQ(error_of("x = " + nested_arrays(16) + "\n"), "");
  EXPECT_EQ(error_of("x = " + nested_arrays(17) + "\n"), "arrays / inline tables nested 17 deep, at most 16 allowed");
  std::string tables = "1";
  for (int i = 0; i < 16; ++i) tables = "{ a = " + tables + " }";
  EXPECT_EQ(error_of("x = " + tables + "\n"), "");
  EXPECT_NE(error_of("x = { a = " + tables + " }\n"), "");
  EXPECT_NE(error_of("x = [{ a = [{ a = [{ a = [{ a = [{ a = [{ a = [{ a = [{ a = [1] }] }] }] }] }] }] }] }]\n"), "");
  // Depth is per value: many arrays one after another, or on many lines, are fine.
  std::string wide = "x = [";
  for (int i = 0; i < 1000; ++i) wide += nested_arrays(15) + ",\n";
  EXPECT_EQ(error_of(wide + "]\n"), "");
  // Table headers are not nesting.
  EXPECT_EQ(error_of("[[a]]\n[[a]]\n[a.b]\nx = " + nested_arrays(16) + "\n"), "");
  EXPECT_EQ(scan_toml("a = 1\nx = [\n" + nested_arrays(40) + "]\n").line, 3u);
}

TEST(TomlLimits, TextSize) {
  const std::string at_limit(kMaxTomlBytes, '#');
  EXPECT_EQ(error_of(at_limit), "");
  const TomlScan over = scan_toml(at_limit + "#");
  EXPECT_EQ(over.error, "text is 16777217 bytes, at most 16777216 (16 MiB) allowed");
  EXPECT_EQ(over.line, 0u);
  EXPECT_EQ(toml_limit_message(over, "x.toml"), "x.toml: " + over.error);
  EXPECT_EQ(toml_limit_message(scan_toml(dotted(17) + "=1"), "studies/x.toml"),
            "studies/x.toml:1: key has 17 dotted parts, at most 16 allowed");
  EXPECT_EQ(toml_limit_message(scan_toml("x = 1"), "x.toml"), "");
}

// Linear and iterative: 16 MiB of hostile text (a 8-million-part key, 16 MiB of '[') is scanned
// quickly and without deep recursion.
TEST(TomlLimits, LinearOnHugeInput) {
  const auto start = std::chrono::steady_clock::now();
  std::string key = dotted((kMaxTomlBytes - 8) / 2);
  EXPECT_NE(error_of(key + " = 1").find("dotted parts"), std::string::npos);
  EXPECT_NE(error_of("x = " + std::string(kMaxTomlBytes - 8, '[')).find("nested 17 deep"), std::string::npos);
  EXPECT_EQ(error_of(std::string(kMaxTomlBytes / 2, '"')), "");
  std::string lines;
  for (std::size_t i = 0; lines.size() < kMaxTomlBytes - 64; ++i) {
    lines += 'k';
    lines += std::to_string(i);
    lines += " = \"v\" # c\n";
  }
  EXPECT_EQ(error_of(lines), "");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0);
}

// Random valid TOML (every string kind with quotes, escapes, brackets, dots and '#' inside; nested
// arrays and inline tables; headers; comments), and random mutations of it that toml++ still
// accepts: the scan never flags a shallow text, and always finds a 17-part key appended after it,
// i.e. it never loses track of where strings, comments and values end.
class RandomToml {
 public:
  explicit RandomToml(unsigned seed) : rng_(seed) {}
  std::string document() {
    std::string doc;
    for (int lines = pick(1, 12); lines > 0; --lines) {
      const int kind = pick(0, 5);
      if (kind == 0) {
        const bool array = pick(0, 1) == 1;
        doc += std::string(array ? "[[" : "[") + "t" + std::to_string(counter_++) + "." + key_part() + (array ? "]]" : "]");
      } else if (kind == 1) {
        doc += "# " + text("\"'[]{}.#=\\");
      } else {
        doc += key() + " = " + value(0) + (pick(0, 3) == 0 ? " # " + text("\"'[]{}.=") : "");
      }
      doc += pick(0, 4) == 0 ? "\r\n" : "\n";
    }
    return doc;
  }
  int pick(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

 private:
  std::string text(const std::string& specials) {
    std::string t;
    for (int n = pick(0, 6); n > 0; --n)
      t += pick(0, 2) ? "ab. "[pick(0, 3)] : specials[static_cast<std::size_t>(pick(0, static_cast<int>(specials.size()) - 1))];
    return t;
  }
  std::string key_part() {
    switch (pick(0, 3)) {
      case 0: return "\"q." + std::to_string(counter_++) + "\\\"]\"";
      case 1: return "'l.#" + std::to_string(counter_++) + "'";
      default: return "k" + std::to_string(counter_++);
    }
  }
  std::string key() {
    std::string k = key_part();
    for (int n = pick(0, 2); n > 0; --n) k += (pick(0, 1) ? " . " : ".") + key_part();
    return k;
  }
  std::string basic() {  // "..." with escapes and the other quote inside
    std::string t = "\"";
    for (int n = pick(0, 6); n > 0; --n) {
      const int c = pick(0, 5);
      t += c == 0 ? "\\\"" : c == 1 ? "\\\\" : c == 2 ? "'" : c == 3 ? "#[{." : "x";
    }
    return t + "\"";
  }
  std::string multiline(char q) {  // three quotes, text with newlines and up to two quotes in a row, three quotes
    const std::string fence(3, q);
    std::string t = fence;
    for (int n = pick(0, 6); n > 0; --n) {
      const int c = pick(0, 5);
      t += c == 0 ? std::string(1, q) + "x" : c == 1 ? std::string(2, q) + "y" : c == 2 ? "\n[a.b]\n" : c == 3 ? "#{" : "z";
      if (q == '"' && pick(0, 4) == 0) t += "\\\"";
    }
    return t + std::string(static_cast<std::size_t>(pick(0, 2)), q) + fence;
  }
  std::string value(int depth) {
    switch (pick(0, depth < 3 ? 8 : 5)) {
      case 0: return std::to_string(pick(-5, 5));
      case 1: return "1.5e3";
      case 2: return basic();
      case 3: return "'lit\"#[.'";
      case 4: return multiline(pick(0, 1) ? '"' : '\'');
      case 5: return "1979-05-27T07:32:00Z";
      case 6:
      case 7: {
        std::string a = "[";
        for (int n = pick(0, 3); n > 0; --n) {
          if (a.size() > 1) a += pick(0, 1) ? ",\n  " : ", ";
          a += value(depth + 1);
          if (pick(0, 3) == 0) a += " # c]\n";
        }
        return a + "]";
      }
      default: {
        std::string t = "{";
        for (int n = pick(0, 3); n > 0; --n) t += (t.size() > 1 ? ", " : " ") + key() + " = " + value(depth + 1);
        return t + " }";
      }
    }
  }
  std::mt19937 rng_;
  int counter_ = 0;
};

// The text with \r and \n shown, for failure messages.
std::string visible(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '\r' ? std::string("\\r") : c == '\n' ? std::string("\\n\n") : std::string(1, c);
  return out;
}

bool toml_accepts(const std::string& text) {
  try {
    const toml::table parsed = toml::parse(std::string_view(text));
    return true;
  } catch (const toml::parse_error&) {
    return false;
  }
}

TEST(TomlLimits, AgreesWithTomlPlusPlusOnRandomText) {
  RandomToml gen(12345);
  const std::string deep = "\n" + dotted(17) + " = 1\n";  // on a line of its own, whatever the text's end
  int accepted = 0, mutated_accepted = 0;
  for (int i = 0; i < 4000; ++i) {
    std::string doc = gen.document();
    for (int m = 0; m < 3; ++m) {
      if (doc.empty() || !toml_accepts(doc)) break;
      ++(m == 0 ? accepted : mutated_accepted);
      ASSERT_EQ(error_of(doc), "") << visible(doc);
      const TomlScan with_deep = scan_toml(doc + deep);
      ASSERT_EQ(with_deep.error, "key has 17 dotted parts, at most 16 allowed") << visible(doc);
      ASSERT_EQ(with_deep.line, static_cast<std::size_t>(std::count(doc.begin(), doc.end(), '\n')) + 2) << visible(doc);
      // A mutation: one character deleted, doubled or replaced by one of TOML's specials.
      const std::size_t at = static_cast<std::size_t>(gen.pick(0, static_cast<int>(doc.size()) - 1));
      switch (gen.pick(0, 2)) {
        case 0: doc.erase(at, 1); break;
        case 1: doc.insert(at, 1, doc[at]); break;
        default: doc[at] = "\"'[]{}.#=\\\n,"[gen.pick(0, 11)]; break;
      }
    }
  }
  EXPECT_GT(accepted, 3000) << "the generator should mostly make valid TOML";
  EXPECT_GT(mutated_accepted, 100);
}

TEST(TomlLimits, FirstComment) {
  EXPECT_EQ(scan_toml("v = 1").first_comment, std::string_view::npos);
  EXPECT_EQ(scan_toml("v = 1 # c").first_comment, 6u);
  EXPECT_EQ(scan_toml("v = \"a # b\"").first_comment, std::string_view::npos);
  EXPECT_EQ(scan_toml("v = ['#', \"#\"] #").first_comment, 15u);
}

TEST(TomlLimits, EveryShippedStudyIsWithinTheLimits) {
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(std::string(hmco::test::source_dir()) + "/studies")) {
    if (entry.path().extension() != ".toml") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(error_of(text), "") << entry.path();
    EXPECT_NO_THROW(load_study_file(entry.path().string(), {})) << entry.path();
    ++files;
  }
  EXPECT_GE(files, 8);
}

// --- the loader uses it (each of these crashed hmco before) ------------------------------------

TEST(StudyInputLimits, DeepKeysInAStudyAreConfigErrors) {
  EXPECT_EQ(config_error(std::string(kJoystickMinimal) + dotted(50000) + " = 1\n"),
            "config: test.toml:3: key has 50000 dotted parts, at most 16 allowed");
  EXPECT_NE(config_error(std::string(kJoystickMinimal) + "[" + dotted(50000) + "]\n").find("test.toml:3: key has 50000"),
            std::string::npos);
  EXPECT_NE(config_error(std::string(kJoystickMinimal) + "[sweep]\n\"scenario.twist_deg\" = [" + nested_arrays(5000) +
                         "]\n")
                .find("test.toml:4: arrays / inline tables nested 17 deep, at most 16 allowed"),
            std::string::npos);
  // A config stored in a result file comes back through load_study_text too (merge, summarize).
  const Study s = load(kJoystickMinimal);
  EXPECT_NE(config_error(s.resolved_toml + "\n" + dotted(50000) + " = 1\n").find("dotted parts"), std::string::npos);
}

TEST(StudyInputLimits, DeepOverridesAreConfigErrors) {
  const std::string base = kJoystickMinimal;
  const std::string key_error = config_error(base, {dotted(50000) + "=1"});
  EXPECT_NE(key_error.find("--set '"), std::string::npos) << key_error;
  EXPECT_NE(key_error.find("key has 50000 dotted parts, at most 16 allowed"), std::string::npos) << key_error;
  EXPECT_LT(key_error.size(), 400u) << "the 100 kB override is cut in the message";
  EXPECT_NE(config_error(base, {"sweep.\"" + dotted(40) + "\"=[1]"}).find("not a known key"), std::string::npos);
  const std::string value_error = config_error(base, {"learning.gamma={a." + dotted(50000) + "=1}"});
  EXPECT_NE(value_error.find("the value of learning.gamma: key has 50001 dotted parts"), std::string::npos) << value_error;
  EXPECT_NE(config_error(base, {"learning.gamma=" + nested_arrays(50000)}).find("nested 17 deep"), std::string::npos);
  EXPECT_NE(config_error(base, {"sweep.\"learning.gamma\"=[" + nested_arrays(16) + "]"}).find("nested 17 deep"),
            std::string::npos);
}

TEST(StudyInputLimits, HugeStudyFileIsRefusedWithoutReadingItAll) {
  const std::filesystem::path path = std::filesystem::path(hmco::test::binary_dir()) / "test_scratch" / "huge_study.toml";
  std::filesystem::create_directories(path.parent_path());
  {
    std::ofstream out(path, std::ios::binary);
    out << kJoystickMinimal;
    out << std::string(kMaxTomlBytes, '#');
  }
  try {
    load_study_file(path.string(), {});
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("16 MiB"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_NE(config_error(std::string(kJoystickMinimal) + std::string(kMaxTomlBytes, '#')).find("16 MiB"),
            std::string::npos);
}

// --- --set: one key = one value -------------------------------------------------------------------

TEST(StudyOverrideText, ControlCharactersAreRejectedNamingTheOverride) {
  for (const std::string& bad :
       {std::string("learning.gamma=0.5\nlearning.alpha0=3"), std::string("learning.gamma=0.5\n"),
        std::string("learning.gamma=0.5\r"), std::string("learning.gamma=\t0.5"),
        std::string("learning.gam\nma=0.5"), std::string("study.description=\"a\x01z\""),
        std::string("study.description=\"a\x7fz\""), std::string("learning.gamma=0.5\0x", 20)}) {
    const std::string e = config_error(kJoystickMinimal, {bad});
    EXPECT_NE(e.find("--set '"), std::string::npos) << e;
    EXPECT_NE(e.find("control character"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << "the message stays on one line: " << e;
  }
  EXPECT_NE(config_error(kJoystickMinimal, {"learning.gamma=0.5\nlearning.alpha0=3"})
                .find("--set 'learning.gamma=0.5\\nlearning.alpha0=3'"),
            std::string::npos);
  // An escaped newline inside a TOML string is text, not a control character.
  EXPECT_NE(load(kJoystickMinimal, {"study.description=\"line 1\\nline 2\""}).resolved_toml.find("line 1\\nline 2"),
            std::string::npos);
}

TEST(StudyOverrideText, TrailingTextAndCommentsAreRejected) {
  for (const char* bad : {"learning.gamma=0.5 learning.alpha0=3", "learning.gamma=0.5, 0.6", "learning.gamma=0.5 0.6",
                          "learning.gamma=[0.5] x", "scenario.start=fixed random", "learning.gamma=0.5 # why",
                          "learning.gamma=0.5#", "study.description=\"a\" # b", "scenario.start=fixed#c"}) {
    const std::string e = config_error(kJoystickMinimal, {bad});
    EXPECT_NE(e.find(std::string("--set '") + bad + "'"), std::string::npos) << e;
    EXPECT_NE(e.find("one key = one TOML value"), std::string::npos) << e;
  }
  EXPECT_NE(config_error(kJoystickMinimal, {"learning.gamma=0.5 # why"}).find("comment"), std::string::npos);
  // '#' and '=' inside a string are text; spaces around the value are fine.
  const Study s = load(kJoystickMinimal, {"study.description=\"a # b = c\"", "learning.gamma =  0.5  "});
  EXPECT_NE(s.resolved_toml.find("description = \"a # b = c\""), std::string::npos) << s.resolved_toml;
  EXPECT_EQ(s.cells[0].learning.gamma, 0.5);
  // '=' inside a quoted key component does not end the key.
  EXPECT_NE(config_error(kJoystickMinimal, {"sweep.\"a=b\"=[1]"}).find("a=b"), std::string::npos);
}

// --- study.name -------------------------------------------------------------------------------------

TEST(StudyName, MustBeAPlainFileName) {
  for (const std::string& bad : {std::string("../x"), std::string("/tmp/x"), std::string("a/b"), std::string(".hidden"),
                                 std::string(".."), std::string(""), std::string("my study"), std::string("a\\\\b"),
                                 std::string(101, 'n'), std::string(300, 'n'), std::string("caf\u00e9")}) {
    const std::string e = config_error(std::string(kJoystickMinimal) + "[study]\nname = \"" + bad + "\"\n");
    EXPECT_NE(e.find("study.name = "), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("plain file name"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("100 characters"), std::string::npos) << bad << ": " << e;
    EXPECT_LT(e.size(), 400u) << e;
    EXPECT_NE(config_error(kJoystickMinimal, {"study.name=\"" + bad + "\""}).find("study.name = "), std::string::npos);
  }
  EXPECT_NE(config_error(std::string(kJoystickMinimal) + "[study]\nname = \"" + std::string(300, 'n') + "\"\n")
                .find("300 characters long"),
            std::string::npos);
  for (const std::string& good : {std::string("joystick_beta10"), std::string("a.b-c_1"), std::string(100, 'n'),
                                  std::string("x.h5"), std::string("0")}) {
    EXPECT_EQ(load(std::string(kJoystickMinimal) + "[study]\nname = \"" + good + "\"\n").name, good);
  }
}

TEST(StudyName, TheDefaultFromTheFileStemIsMadeValid) {
  EXPECT_EQ(load_study_text(kJoystickMinimal, {}, "dir/my study (v2).toml").name, "my_study__v2_");
  EXPECT_EQ(load_study_text(kJoystickMinimal, {}, "dir/.hidden.toml").name, "hidden");
  EXPECT_EQ(load_study_text(kJoystickMinimal, {}, "dir/" + std::string(200, 's') + ".toml").name, std::string(100, 's'));
  EXPECT_EQ(load_study_text(kJoystickMinimal, {}, "dir/...toml").name, "study");
  EXPECT_EQ(load_study_text(kJoystickMinimal, {}, "studies/thesis/joystick_beta10.toml").name, "joystick_beta10");
}

// --- numbers on the command line --------------------------------------------------------------------

TEST(CliNumbers, IntegersAreParsedExactly) {
  std::int64_t v = -7;
  const std::int64_t max = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(parse_int_arg("--seed", "99999999999999999999", 0, max, &v, "[0, 2^63-1]"),
            "--seed 99999999999999999999 is out of range: allowed [0, 2^63-1]");
  EXPECT_EQ(parse_int_arg("--seed", "18446744073709551615", 0, max, &v, "[0, 2^63-1]"),
            "--seed 18446744073709551615 is out of range: allowed [0, 2^63-1]");
  EXPECT_EQ(parse_int_arg("--seed", "9223372036854775808", 0, max, &v), "--seed 9223372036854775808 is out of range: "
                                                                         "allowed [0, 9223372036854775807]");
  EXPECT_EQ(parse_int_arg("--seed", "-1", 0, max, &v), "--seed -1 is out of range: allowed [0, 9223372036854775807]");
  for (const char* garbage : {"", " 1", "1 ", "+1", "1e3", "1.0", "0x10", "12abc", "one", "--1", "1\n"}) {
    EXPECT_NE(parse_int_arg("--threads", garbage, 0, 1024, &v).find("is not an integer: allowed [0, 1024]"),
              std::string::npos)
        << garbage;
  }
  EXPECT_EQ(v, -7) << "nothing is stored on failure";
  EXPECT_EQ(parse_int_arg("--seed", "9223372036854775807", 0, max, &v), "");
  EXPECT_EQ(v, max);
  EXPECT_EQ(parse_int_arg("--threads", "007", 0, 1024, &v), "");
  EXPECT_EQ(v, 7);
}

TEST(CliNumbers, FloatsMustBeFiniteAndInRange) {
  double x = -7;
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "infinity"}) {
    EXPECT_EQ(parse_number_arg("--checkpoint-seconds", bad, 0, 1e6, true, false, &x),
              std::string("--checkpoint-seconds ") + bad + " is not a finite number: allowed (0, 1e6]");
  }
  EXPECT_EQ(parse_number_arg("--checkpoint-seconds", "1e400", 0, 1e6, true, false, &x),
            "--checkpoint-seconds 1e400 is out of range: allowed (0, 1e6]");
  EXPECT_EQ(parse_number_arg("--checkpoint-seconds", "0", 0, 1e6, true, false, &x),
            "--checkpoint-seconds 0 is out of range: allowed (0, 1e6]");
  for (const char* garbage : {"", "1,5", " 1", "+1", "0x1p3", "1s", "five"})
    EXPECT_NE(parse_number_arg("--angle0", garbage, -1, 1, false, false, &x).find("is not a number"), std::string::npos)
        << garbage;
  EXPECT_EQ(x, -7);
  EXPECT_EQ(parse_number_arg("--checkpoint-seconds", "0.25", 0, 1e6, true, false, &x), "");
  EXPECT_EQ(x, 0.25);
  EXPECT_EQ(parse_number_arg("--checkpoint-seconds", "1e6", 0, 1e6, true, false, &x), "");
}

// Ranges in messages: shortest round-trip numbers, never DBL_MAX's 309 digits; infinite ends open.
TEST(CliNumbers, RangeTexts) {
  EXPECT_EQ(interval_text(0, kInf, true, false), "(0, inf)");
  EXPECT_EQ(interval_text(-kInf, kInf, false, false), "(-inf, inf)");
  EXPECT_EQ(interval_text(0, 1, false, true), "[0, 1)");
  EXPECT_EQ(interval_text(0, 1e12, true, false), "(0, 1e12]");
  EXPECT_EQ(interval_text(0, DBL_MAX, false, false), "[0, 1.7976931348623157e+308]");
  EXPECT_EQ(bound_text(0.1), "0.1");
  EXPECT_EQ(bound_text(100000), "100000");
  double x = 0;
  const std::string e = parse_number_arg("--x", "-1", 0, DBL_MAX, true, false, &x);
  EXPECT_LT(e.size(), 80u) << e;
}

}  // namespace
}  // namespace hmco::config::testing
