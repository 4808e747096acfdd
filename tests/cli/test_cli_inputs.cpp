// Hostile command lines and study files given to the hmco program: every bad input ends with exit 2
// and one message naming the key or option and what is allowed, before any work and without
// leaving a file; failures beyond the input end with exit 1 and a message, never a crash (each case
// here used to segfault, abort, run with a clamped value, or write NaN rows or over a file).
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "cli_process.hpp"
#include "tests/sanitized.hpp"
#include "tests/test_paths.hpp"

namespace hmco {
namespace {

using testing::ProcessResult;
using testing::preset;
using testing::run_hmco;
namespace fs = std::filesystem;

// A word for /bin/sh (popen): single-quoted, so newlines and control characters pass verbatim.
std::string q(const std::string& word) {
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// A whole shell command line (for ulimit and signal dispositions), stdout and stderr captured.
ProcessResult run_shell(const std::string& command) {
  ProcessResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string dotted(std::size_t parts) {
  std::string key = "a";
  for (std::size_t i = 1; i < parts; ++i) key += ".a";
  return key;
}

// A quick joystick study: 2 cells × 6 replicates, short loops.
std::string small_study(const fs::path& dir) {
  const fs::path path = dir / "small.toml";
  std::ofstream(path) << "[study]\nname = \"small\"\nreplicates = 6\nseed = 3\n[scenario]\nkind = \"joystick\"\n"
                         "twist_deg = 40\n[learning]\nn_min = 5\nn_max = 15\nmax_updates = 12\n[sweep]\n"
                         "\"scenario.start\" = [\"fixed\", \"random\"]\n";
  return path.string();
}

// No message may print a bound as DBL_MAX's 309 digits (or any number that long).
bool has_runaway_number(const std::string& text) { return std::regex_search(text, std::regex("[0-9]{30}")); }

// The files in `dir` (names only), to see that nothing — not even a temporary file — was left.
std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(CliInputs, DeepTomlIsAConfigErrorOnEveryCommand) {
  const fs::path dir = testing::scratch_dir("inputs_deep");
  const fs::path deep = dir / "deep.toml";
  std::ofstream(deep) << "[scenario]\nkind = \"seesaw\"\n" << dotted(50000) << " = 1\n";
  const std::string expected = "deep.toml:3: key has 50000 dotted parts, at most 16 allowed";
  const fs::path out = dir / "out.h5";
  for (const std::string& command : {"plan " + deep.string(), "run " + deep.string() + " -q -o " + out.string(),
                                     "simulate " + deep.string(), "simulate " + deep.string() + " -o " + (dir / "r.csv").string()}) {
    const ProcessResult r = run_hmco(command);
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.output.substr(0, 300);
    EXPECT_NE(r.output.find(expected), std::string::npos) << command << ": " << r.output.substr(0, 300);
  }
  std::ofstream(dir / "header.toml") << "[scenario]\nkind = \"seesaw\"\n[" << dotted(50000) << "]\n";
  const ProcessResult header = run_hmco("plan " + (dir / "header.toml").string());
  EXPECT_EQ(header.exit_code, 2) << header.output.substr(0, 300);
  EXPECT_NE(header.output.find("header.toml:3: key has 50000 dotted parts"), std::string::npos);

  // The presets listing reads every file of a directory: a deep one is listed as invalid.
  fs::create_directories(dir / "presets" / "thesis");
  fs::copy_file(deep, dir / "presets" / "thesis" / "deep.toml");
  fs::copy_file(preset("thesis/seesaw_human.toml"), dir / "presets" / "thesis" / "seesaw_human.toml");
  const ProcessResult presets = run_hmco("presets --dir " + (dir / "presets").string());
  EXPECT_EQ(presets.exit_code, 0) << presets.output.substr(0, 300);
  EXPECT_NE(presets.output.find("INVALID: config: " + (dir / "presets" / "thesis" / expected).string()),
            std::string::npos)
      << presets.output.substr(0, 600);
  EXPECT_NE(presets.output.find("2 cells × 100 replicates"), std::string::npos) << presets.output.substr(0, 600);
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"deep.toml", "header.toml", "presets"}));
}

TEST(CliInputs, DeepOverridesAreConfigErrors) {
  const std::string study = preset("thesis/seesaw_human.toml");
  const fs::path dir = testing::scratch_dir("inputs_deep_set");
  const std::string out = (dir / "o.h5").string();
  for (const std::string& set : {dotted(50000) + "=1", "learning.gamma={" + dotted(50000) + "=1}",
                                 "learning.gamma=" + std::string(60000, '[') + std::string(60000, ']'),
                                 std::string("agents.machine.bounds.kd=[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]")}) {
    for (const std::string& command : {"plan " + study, "run " + study + " -q -o " + out, "simulate " + study}) {
      const ProcessResult r = run_hmco(command + " --set " + q(set));
      EXPECT_EQ(r.exit_code, 2) << command << " --set " << set.substr(0, 40) << ": " << r.output.substr(0, 300);
      EXPECT_NE(r.output.find("--set '"), std::string::npos) << r.output.substr(0, 300);
      EXPECT_TRUE(r.output.find("dotted parts, at most 16 allowed") != std::string::npos ||
                  r.output.find("nested 17 deep, at most 16 allowed") != std::string::npos)
          << r.output.substr(0, 300);
      EXPECT_LT(r.output.size(), 1000u) << "a 100 kB override is cut in the message";
    }
  }
  EXPECT_TRUE(files_in(dir).empty());
}

TEST(CliInputs, AnOverrideIsOneKeyEqualsOneValue) {
  const fs::path dir = testing::scratch_dir("inputs_set");
  const std::string study = small_study(dir);
  const std::string out = (dir / "o.h5").string();
  struct Case {
    std::string set;
    const char* must_contain;
  };
  const Case cases[] = {
      {"learning.gamma=0.5\nlearning.alpha0=3", "control character (\\n"},
      {"learning.gamma=0.5\n", "control character"},
      {"learning.gamma=\t0.5", "control character (\\t"},
      {"study.description=\"a\x01z\"", "control character (\\x01"},
      {"learning.gamma=0.5 learning.alpha0=3", "one key = one TOML value"},
      {"learning.gamma=0.5, learning.alpha0=3", "one key = one TOML value"},
      {"learning.gamma=0.5 # why", "comment"},
  };
  for (const Case& c : cases) {
    for (const std::string& command : {"run " + study + " -q -o " + out, "plan " + study}) {
      const ProcessResult r = run_hmco(command + " --set " + q(c.set));
      EXPECT_EQ(r.exit_code, 2) << c.set << ": " << r.output;
      EXPECT_NE(r.output.find("--set '"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find(c.must_contain), std::string::npos) << c.set << ": " << r.output;
      EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
    }
  }
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"small.toml"});
  const ProcessResult good = run_hmco("plan " + study + " --set " + q("study.description=\"a # b\"") + " --set " +
                                      q("learning.gamma = 0.5"));
  EXPECT_EQ(good.exit_code, 0) << good.output;
}

struct BadOption {
  std::string args;
  std::string must_contain;  // the option and what is allowed
};

TEST(CliInputs, NumericRunOptionsAreParsedExactly) {
  const fs::path dir = testing::scratch_dir("inputs_run_numbers");
  const std::string study = small_study(dir);
  const std::string out = (dir / "o.h5").string();
  const std::vector<BadOption> cases = {
      {"--seed 99999999999999999999", "--seed 99999999999999999999 is out of range: allowed [0, 2^63-1]"},
      {"--seed 18446744073709551616", "--seed 18446744073709551616 is out of range: allowed [0, 2^63-1]"},
      {"--seed 9223372036854775808", "--seed 9223372036854775808 is out of range: allowed [0, 2^63-1]"},
      {"--seed -1", "--seed -1 is out of range: allowed [0, 2^63-1]"},
      {"--seed 1.5", "--seed 1.5 is not an integer: allowed [0, 2^63-1]"},
      {"--seed 1e3", "--seed 1e3 is not an integer"},
      {"--seed ' 7'", "--seed  7 is not an integer"},
      {"--seed abc", "--seed abc is not an integer"},
      {"--threads 99999999999", "--threads 99999999999 is out of range: allowed [0, 1024]"},
      {"--threads -1", "--threads -1 is out of range: allowed [0, 1024]"},
      {"--threads 1025", "allowed [0, 1024]"},
      {"--threads 2.5", "--threads 2.5 is not an integer"},
      {"--lanes 2147483648", "--lanes 2147483648 is out of range: allowed [0, 1048576]"},
      {"--lanes -5", "--lanes -5 is out of range"},
      {"--checkpoint-seconds nan", "--checkpoint-seconds nan is not a finite number: allowed (0, 1e6]"},
      {"--checkpoint-seconds inf", "--checkpoint-seconds inf is not a finite number: allowed (0, 1e6]"},
      {"--checkpoint-seconds -1", "--checkpoint-seconds -1 is out of range: allowed (0, 1e6]"},
      {"--checkpoint-seconds 0", "--checkpoint-seconds 0 is out of range: allowed (0, 1e6]"},
      {"--checkpoint-seconds 1e400", "--checkpoint-seconds 1e400 is out of range: allowed (0, 1e6]"},
      {"--checkpoint-seconds 5s", "--checkpoint-seconds 5s is not a number"},
      {"--checkpoint-runs 0", "--checkpoint-runs 0 is out of range: allowed [1, 1e12]"},
      {"--checkpoint-runs 99999999999999999999", "--checkpoint-runs 99999999999999999999 is out of range"},
      {"--checkpoint-runs 1e3", "--checkpoint-runs 1e3 is not an integer"},
      {"--shard 0/99999999999999999999", "--shard 0/99999999999999999999: expected I/N"},
      {"--shard 1/0", "--shard 1/0: expected I/N"},
      {"--shard -1/2", "expected I/N"},
      {"--shard 2/2", "expected I/N"},
      {"--shard 1/2/3", "expected I/N"},
  };
  for (const BadOption& c : cases) {
    const ProcessResult r = run_hmco("run " + study + " -q -o " + out + " " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_EQ(r.output.rfind("hmco run: --", 0), 0u) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.must_contain), std::string::npos) << c.args << ": " << r.output;
    EXPECT_FALSE(has_runaway_number(r.output)) << c.args << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  // The top of the range still works, and is the seed the file records.
  const ProcessResult top = run_hmco("run " + study + " -q -o " + out + " --seed 9223372036854775807 --threads 1 "
                                     "--lanes 3 --checkpoint-seconds 0.5 --checkpoint-runs 7");
  ASSERT_EQ(top.exit_code, 0) << top.output;
  const ProcessResult seed = run_shell("h5dump -a seed " + out);
  EXPECT_NE(seed.output.find("9223372036854775807"), std::string::npos) << seed.output;
}

TEST(CliInputs, NumericSimulateOptionsAreParsedExactly) {
  const std::string study = preset("thesis/seesaw_human.toml");  // 2 cells; bounds.kd = [1, 250]
  const fs::path dir = testing::scratch_dir("inputs_sim_numbers");
  const fs::path free_study = dir / "free.toml";  // no bounds: the init range [-1e6, 1e6] holds
  std::ofstream(free_study) << "[scenario]\nkind = \"seesaw\"\n";
  const std::vector<BadOption> cases = {
      {"--steps -1", "--steps -1 is out of range: allowed [0, 1e6]"},
      {"--steps 99999999999", "--steps 99999999999 is out of range: allowed [0, 1e6]"},
      {"--steps 1000001", "allowed [0, 1e6]"},
      {"--steps 1.5", "--steps 1.5 is not an integer"},
      {"--cell -1", "--cell -1 is out of range: allowed [0, cells - 1]"},
      {"--cell 99999999999", "--cell 99999999999 is out of range"},
      {"--cell 2", "--cell 2 is out of range: allowed [0, 1]"},
      {"--angle0 nan", "--angle0 nan is not a finite number: allowed [-3.14159, 3.14159]"},
      {"--angle0 -inf", "--angle0 -inf is not a finite number"},
      {"--angle0 4", "--angle0 4 is out of range: allowed [-3.14159, 3.14159]"},
      {"--angle0 x", "--angle0 x is not a number"},
      {"--param kd=nan", "--param kd = nan is not a finite number: allowed [1, 250] (agents.machine.bounds.kd"},
      {"--param kd=inf", "--param kd = inf is not a finite number: allowed [1, 250]"},
      {"--param machine.kd=-inf", "--param machine.kd = -inf is not a finite number"},
      {"--param kd=1e400", "--param kd = 1e400 is out of range: allowed [1, 250]"},
      {"--param kd=300", "--param kd = 300 is out of range: allowed [1, 250]"},
      {"--param kd=0.5", "--param kd = 0.5 is out of range: allowed [1, 250]"},
      {"--param 'kd=1 2'", "--param kd = 1 2 is not a number"},
      {"--param kd=", "--param kd = \"\" is not a number"},
      {"--param kd", "--param kd: expected NAME=VALUE"},
      {"--param kx=1", "--param kx is not a learned parameter; parameters: machine.kd"},
  };
  for (const BadOption& c : cases) {
    const ProcessResult r = run_hmco("simulate " + study + " " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_EQ(r.output.rfind("hmco simulate: --", 0), 0u) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.must_contain), std::string::npos) << c.args << ": " << r.output;
    EXPECT_EQ(r.output.find("nan,"), std::string::npos) << "no rows: " << r.output;
  }
  const ProcessResult unbounded = run_hmco("simulate " + free_study.string() + " --param kd=2e6");
  EXPECT_EQ(unbounded.exit_code, 2) << unbounded.output;
  EXPECT_NE(unbounded.output.find("--param kd = 2e6 is out of range: allowed [-1e6, 1e6] (the range of "
                                  "agents.machine.init.kd)"),
            std::string::npos)
      << unbounded.output;
  const ProcessResult good = run_hmco("simulate " + study + " --param kd=250 --cell 1 --steps 2 --angle0=-0.25");
  EXPECT_EQ(good.exit_code, 0) << good.output;
  EXPECT_NE(good.output.find("\n0,-0.25,0,0,"), std::string::npos) << good.output;
}

TEST(CliInputs, SimulateOutputIsCheckedAndAppearsOnlyComplete) {
  const fs::path dir = testing::scratch_dir("inputs_sim_output");
  const fs::path study = dir / "study.toml";
  fs::copy_file(preset("thesis/seesaw_human.toml"), study);
  const std::string study_text = read_text(study);
  const std::string sim = "simulate " + study.string() + " --steps 3 ";
  const fs::path csv = dir / "r.csv";

  ASSERT_EQ(run_hmco(sim + "--param kd=6.32 -o " + csv.string()).exit_code, 0);
  const std::string first = read_text(csv);
  EXPECT_EQ(first.rfind("time_s,angle_rad", 0), 0u) << first;
  // An existing output is refused without --overwrite, and left as it was.
  const ProcessResult again = run_hmco(sim + "-o " + csv.string());
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find(csv.string() + " exists; pass --overwrite"), std::string::npos) << again.output;
  EXPECT_EQ(read_text(csv), first);
  ASSERT_EQ(run_hmco(sim + "-o " + csv.string() + " --overwrite").exit_code, 0);
  EXPECT_NE(read_text(csv), first);

  // Never the study file, however it is named, even with --overwrite.
  fs::create_symlink(study, dir / "link.toml");
  for (const fs::path& target : {study, dir / "." / "study.toml", dir / "link.toml"}) {
    const ProcessResult r = run_hmco(sim + "--overwrite -o " + target.string());
    EXPECT_EQ(r.exit_code, 2) << target << ": " << r.output;
    EXPECT_NE(r.output.find("is the study file itself"), std::string::npos) << r.output;
  }
  EXPECT_EQ(read_text(study), study_text);

  // Paths that cannot work are refused before any work, naming the path.
  const std::string long_name(256, 'n');
  const std::vector<std::pair<std::string, std::string>> bad = {
      {dir.string(), " is a directory"},
      {dir.string() + "/", " names a directory, not a file"},
      {(dir / "missing" / "x.csv").string(), "the directory " + (dir / "missing").string() + " does not exist"},
      {(csv / "x.csv").string(), csv.string() + " is not a directory"},
      // NAME_MAX less the room for ".building", the name the file has until it is complete
      {(dir / (long_name + ".csv")).string(), "the file name has 260 bytes; with the '.building'"},
      {"/dev/null", "/dev/null exists and is not a regular file"},
  };
  for (const auto& [path, message] : bad) {
    const ProcessResult r = run_hmco(sim + "--overwrite -o " + q(path));
    EXPECT_EQ(r.exit_code, 2) << path << ": " << r.output;
    EXPECT_NE(r.output.find("hmco simulate: -o "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << path << ": " << r.output;
  }

  // HDF5 output, then a write that fails half way (file size limit): exit 1, and neither a half
  // file nor a temporary one is left; the old file is untouched.
  ASSERT_EQ(run_hmco(sim + "-o " + (dir / "r.h5").string()).exit_code, 0);
  EXPECT_EQ(run_shell("h5ls " + (dir / "r.h5").string() + " > /dev/null").exit_code, 0);
  const std::string before = read_text(csv);
  for (const std::string& target : {csv.string() + " --overwrite", (dir / "big.csv").string(), (dir / "big.h5").string()}) {
    const ProcessResult r = run_shell("ulimit -f 64; trap '' XFSZ; exec " + std::string(hmco::test::hmco_exe()) + " simulate " +
                                      study.string() + " --steps 100000 -o " + target);
    EXPECT_EQ(r.exit_code, 1) << target << ": " << r.output;
    EXPECT_NE(r.output.find("hmco simulate: cannot write"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("HDF5-DIAG"), std::string::npos) << "one line, not HDF5's stack: " << r.output;
  }
  EXPECT_EQ(read_text(csv), before);
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"link.toml", "r.csv", "r.h5", "study.toml"}));
}

TEST(CliInputs, StudyNameMustBeAPlainFileName) {
  const fs::path dir = testing::scratch_dir("inputs_name");
  const std::string study = small_study(dir);
  for (const std::string& name : {std::string("../x"), std::string("/tmp/x"), std::string("a/b"), std::string(".x"),
                                  std::string(300, 'n')}) {
    const ProcessResult r = run_hmco("plan " + study + " --set " + q("study.name=\"" + name + "\""));
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output;
    EXPECT_NE(r.output.find("study.name = "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("plain file name"), std::string::npos) << r.output;
  }
  std::ofstream(dir / "abs.toml") << "[study]\nname = \"/tmp/hmco_name_test\"\n[scenario]\nkind = \"seesaw\"\n";
  const ProcessResult r = run_hmco("run " + (dir / "abs.toml").string() + " -q -o " + (dir / "o.h5").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("study.name"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "o.h5"));
}

// main() is the boundary: an exception no command catches is a message and exit 1, not an abort.
TEST(CliInputs, UncaughtFailuresExitOneWithAMessage) {
  const fs::path dir = testing::scratch_dir("inputs_boundary");
  fs::create_directories(dir / "presets");
  fs::create_symlink("thesis", dir / "presets" / "thesis");  // a loop: stat fails with ELOOP
  const ProcessResult loop = run_hmco("presets --dir " + (dir / "presets").string());
  EXPECT_EQ(loop.exit_code, 1) << loop.output;
  EXPECT_NE(loop.output.find("hmco: " + (dir / "presets" / "thesis").string() + ": "), std::string::npos)
      << loop.output;
}


TEST(CliInputs, OutOfMemoryExitsOneWithAMessage) {
#ifdef HMCO_SANITIZED
  GTEST_SKIP() << "sanitizers reserve more address space than the limit allows";
#else
  // A 10^6-step rollout needs 48 MB for its six columns alone: more than a 40 MB address space.
  const ProcessResult r = run_shell("(ulimit -v 40000; exec " + std::string(hmco::test::hmco_exe()) + " simulate " +
                                    preset("thesis/seesaw_human.toml") + " --steps 1000000 > /dev/null)");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("hmco: out of memory"), std::string::npos) << r.output;
#endif
}

}  // namespace
}  // namespace hmco
