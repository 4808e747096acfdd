// The C++ readers — `hmco summarize` (summarize_command) and `hmco merge` (merge_command, with
// inspect_result and for_each_record) — on crafted files whose whole-file checksum is valid:
//   - bytes changed inside HDF5's own metadata (the global heap of the variable-length strings,
//     object headers, B-trees, fractal heaps, the superblock), HDF5's checksums of those structures
//     recomputed (tests/analysis/hdf5_metadata.hpp) and the file re-stamped: exit 0 or 2, never a
//     crash of the reading process (libhdf5 crashes on some of them; the reader process turns that
//     into exit 2);
//   - files that are not what they say: a link to another file, a soft link, a group, data stored
//     outside the file or behind an unknown filter, a config_toml that does not describe the data:
//     both commands exit 2 with the same message.
// The golden files (data/golden, schema 2) are the originals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <stdlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "analysis/results/file_checksum.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/results/result_records.hpp"
#include "analysis/results/study_match.hpp"
#include "studies/cli/commands.hpp"
#include "studies/config/study_loader.hpp"
#include "tests/analysis/hdf5_metadata.hpp"
#include "tests/analysis/scratch_dir.hpp"

namespace hmco {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string golden(const std::string& name) {
  return (fs::path(test::source_dir()) / "data" / "golden" / (name + ".h5")).string();
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(bytes.data()),
                                                                 static_cast<std::streamsize>(bytes.size()));
}

struct Outcome {
  int exit_code = -1;
  std::string err;
};

Outcome summarize(const std::string& path) {
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  Outcome o;
  o.exit_code = cli::summarize_command(path, std::nullopt, false);
  ::testing::internal::GetCapturedStdout();
  o.err = ::testing::internal::GetCapturedStderr();
  return o;
}

// A directory for the many files the loops below write: on tmpfs when there is one (merge fsyncs its
// output), removed at the end.
class FastDir {
 public:
  FastDir() {
    std::error_code error;
    fs::path base = fs::exists("/dev/shm", error) ? fs::path("/dev/shm") : results::testing::scratch_dir();
    std::string pattern = (base / "hmco_hostile_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) pattern = results::testing::scratch_dir().string();
    path_ = pattern;
  }
  ~FastDir() {
    std::error_code error;
    fs::remove_all(path_, error);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

Outcome merge(const std::string& path, const fs::path& dir) {
  cli::MergeArgs args;
  args.output = (dir / "merged.h5").string();
  args.inputs = {path};
  args.overwrite = true;
  args.command_line = "hmco merge -o merged.h5 --overwrite " + path;
  ::testing::internal::CaptureStderr();
  Outcome o;
  o.exit_code = cli::merge_command(args);
  o.err = ::testing::internal::GetCapturedStderr();
  return o;
}

// ---- HDF5's metadata changed and made consistent again ------------------------------------------

TEST(CraftedMetadata, TheHelperFindsEveryKindOfStructure) {
  const std::vector<std::uint8_t> bytes = read_bytes(golden("seesaw_duo_tiny"));
  std::map<std::string, int> kinds;
  for (const testing::MetadataRegion& r : testing::metadata_regions(bytes)) ++kinds[r.kind];
  for (const char* kind : {"SUPER", "OHDR", "OCHK", "BTHD", "BTLF", "FRHP", "FSHD", "GCOL", "TREE"})
    EXPECT_GE(kinds[kind], 1) << kind << " (a layout assumption of hdf5_metadata.hpp no longer holds)";
  EXPECT_GE(kinds["OHDR"], 20);  // one per dataset
}

// One change inside a region: one to eight bytes set, flipped or replaced by an extreme value.
void mutate(std::vector<std::uint8_t>& b, const testing::MetadataRegion& r, std::mt19937_64& rng) {
  const std::size_t at = r.begin + rng() % (r.end - r.begin);
  switch (rng() % 4) {
    case 0: b[at] ^= static_cast<std::uint8_t>(1 + rng() % 255); break;
    case 1: b[at] = 0; break;
    case 2:
      for (std::size_t i = at; i < std::min(at + 8, r.end); ++i) b[i] = 0xff;
      break;
    default:
      for (std::size_t i = at; i < std::min(at + 8, r.end); ++i) b[i] = static_cast<std::uint8_t>(rng());
  }
}

// Every kind of structure, changed `per_kind` times in each golden file: summarize and merge end
// with 0 or 2 (a message naming the file), and this process survives every one of them.
TEST(CraftedMetadata, NoChangedStructureCrashesAReader) {
  const FastDir fast;
  const fs::path& dir = fast.path();
  constexpr int kPerKind = 4;
  std::mt19937_64 rng(20261222);
  int trials = 0, refused = 0, crashed = 0;
  for (const char* name : {"joystick_tiny", "seesaw_duo_tiny"}) {
    const std::vector<std::uint8_t> original = read_bytes(golden(name));
    const std::vector<testing::MetadataRegion> regions = testing::metadata_regions(original);
    std::map<std::string, std::vector<const testing::MetadataRegion*>> by_kind;
    for (const testing::MetadataRegion& r : regions) by_kind[r.kind].push_back(&r);
    for (const auto& [kind, all] : by_kind) {
      for (int t = 0; t < kPerKind; ++t) {
        std::vector<std::uint8_t> bytes = original;
        mutate(bytes, *all[rng() % all.size()], rng);
        testing::fix_checksums(bytes, regions);
        const std::string path = (dir / (std::string(name) + "_" + kind + "_" + std::to_string(t) + ".h5")).string();
        write_bytes(path, bytes);
        results::stamp_file_checksum(path);
        for (const Outcome& o : {summarize(path), merge(path, dir)}) {
          ++trials;
          EXPECT_TRUE(o.exit_code == 0 || o.exit_code == 2) << path << ": exit " << o.exit_code << ": " << o.err;
          if (o.exit_code != 2) continue;
          ++refused;
          crashed += o.err.find("libhdf5 failed") != std::string::npos;
          EXPECT_THAT(o.err, HasSubstr(path + ": ")) << kind;
        }
        fs::remove(path);
      }
    }
  }
  std::printf("%d reads of changed structures: %d refused, %d of them a libhdf5 crash contained\n", trials, refused,
              crashed);
  EXPECT_GT(refused, 0);
}

// The case: one byte of the global heap (the variable-length strings: config_toml, names,
// labels) changed and the file re-stamped. libhdf5 1.10 crashes on some of these (a segfault or a
// double free); the readers must answer with exit 0 or 2 each time.
TEST(CraftedMetadata, GlobalHeapBytesAreContained) {
  const FastDir fast;
  const fs::path& dir = fast.path();
  const std::string path = (dir / "heap.h5").string();
  std::mt19937_64 rng(7);
  int crashed = 0;
  for (const char* name : {"seesaw_tiny", "joystick_fail"}) {
    const std::vector<std::uint8_t> original = read_bytes(golden(name));
    std::vector<testing::MetadataRegion> heaps;
    for (const testing::MetadataRegion& r : testing::metadata_regions(original))
      if (r.kind == "GCOL") heaps.push_back(r);
    ASSERT_FALSE(heaps.empty()) << name;
    for (int t = 0; t < 40; ++t) {
      std::vector<std::uint8_t> bytes = original;
      const testing::MetadataRegion& heap = heaps[rng() % heaps.size()];
      const std::size_t at = heap.begin + rng() % std::min<std::size_t>(heap.end - heap.begin, 4096);
      bytes[at] = static_cast<std::uint8_t>(bytes[at] + 1 + rng() % 255);
      write_bytes(path, bytes);
      results::stamp_file_checksum(path);
      const Outcome s = summarize(path);
      EXPECT_TRUE(s.exit_code == 0 || s.exit_code == 2) << name << " byte " << at << ": " << s.err;
      crashed += s.err.find("libhdf5 failed") != std::string::npos;
    }
  }
  std::printf("global heap: %d of 80 changed bytes crashed libhdf5, contained\n", crashed);
}

// ---- files that are not what they say -----------------------------------------------------------

// A copy of golden `name` changed through HDF5 by `edit`, re-stamped.
std::string edited(const fs::path& dir, const std::string& name, const std::function<void(hid_t)>& edit,
                   const std::string& as = "edited.h5") {
  const std::string path = (dir / as).string();
  fs::copy_file(golden(name), path, fs::copy_options::overwrite_existing);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  EXPECT_GE(file, 0);
  edit(file);
  EXPECT_GE(H5Fclose(file), 0);
  results::stamp_file_checksum(path);
  return path;
}

void set_text_attribute(hid_t object, const char* name, const std::string& value) {
  H5Adelete(object, name);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* text = value.c_str();
  EXPECT_GE(H5Awrite(a, type, &text), 0);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

std::string text_attribute(const std::string& path, const char* name) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t a = H5Aopen(file, name, H5P_DEFAULT);
  const hid_t type = H5Aget_type(a);
  char* text = nullptr;
  H5Aread(a, type, &text);
  std::string value = text ? text : "";
  H5free_memory(text);
  H5Tclose(type);
  H5Aclose(a);
  H5Fclose(file);
  return value;
}

// A dataset of `n` float64 zeros named `name` (replacing one) with the given creation properties.
void replace_with(hid_t file, const char* name, hsize_t n, hid_t dcpl) {
  H5Ldelete(file, name, H5P_DEFAULT);
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t ds = H5Dcreate2(file, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  EXPECT_GE(ds, 0) << name;
  std::vector<double> zeros(n, 0.0);
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
  H5Dclose(ds);
  H5Sclose(space);
}

std::string replaced_line(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

// Both commands refuse the file with exit 2 and a message holding `fragment`.
void both_refuse(const std::string& path, const fs::path& dir, const std::string& fragment) {
  const Outcome s = summarize(path), m = merge(path, dir);
  EXPECT_EQ(s.exit_code, 2) << s.err;
  EXPECT_THAT(s.err, HasSubstr("hmco summarize: " + path + ": "));
  EXPECT_THAT(s.err, HasSubstr(fragment));
  EXPECT_EQ(m.exit_code, 2) << m.err;
  EXPECT_THAT(m.err, HasSubstr("hmco merge: " + path + ": "));
  EXPECT_THAT(m.err, HasSubstr(fragment));
  EXPECT_FALSE(fs::exists(dir / "merged.h5"));
}

TEST(ForeignContent, AnExternalLinkIsRefused) {
  const fs::path dir = results::testing::scratch_dir();
  const std::string other = (dir / "other.h5").string();
  fs::copy_file(golden("joystick_fail"), other);
  const std::string path = edited(dir, "joystick_tiny", [&](hid_t f) {
    H5Ldelete(f, "theta", H5P_DEFAULT);
    EXPECT_GE(H5Lcreate_external(other.c_str(), "/theta", f, "theta", H5P_DEFAULT, H5P_DEFAULT), 0);
  });
  both_refuse(path, dir, "'theta' is an external link; a result file holds only its own datasets (hard links)");
}

TEST(ForeignContent, ASoftLinkOrAGroupIsRefused) {
  const fs::path dir = results::testing::scratch_dir();
  both_refuse(edited(dir, "joystick_tiny",
                     [](hid_t f) { H5Lcreate_soft("/theta", f, "extra", H5P_DEFAULT, H5P_DEFAULT); }),
              dir, "'extra' is a soft link");
  both_refuse(edited(dir, "joystick_tiny",
                     [](hid_t f) { H5Gclose(H5Gcreate2(f, "extra", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)); }),
              dir, "'extra' is not a dataset");
}

TEST(ForeignContent, DataOutsideTheFileOrBehindAnUnknownFilterIsRefused) {
  const fs::path dir = results::testing::scratch_dir();
  const std::string raw = (dir / "raw.bin").string();
  std::ofstream(raw, std::ios::binary) << std::string(16 * 8, '\0');
  both_refuse(edited(dir, "joystick_tiny", [&](hid_t f) {
                const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
                H5Pset_external(dcpl, raw.c_str(), 0, 16 * 8);
                replace_with(f, "n_steps", 16, dcpl);
                H5Pclose(dcpl);
              }),
              dir, "'n_steps' stores its data in external files");
  both_refuse(edited(dir, "joystick_tiny", [&](hid_t f) {
                const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
                const hsize_t n = 16;
                H5Pset_chunk(dcpl, 1, &n);
                H5Pset_scaleoffset(dcpl, H5Z_SO_FLOAT_DSCALE, 2);
                replace_with(f, "zeta", 16, dcpl);
                H5Pclose(dcpl);
              }),
              dir, "'zeta' uses HDF5 filter 6; hmco writes only shuffle (2), deflate (1) and Fletcher-32 (3)");
  const std::string other = (dir / "other.h5").string();
  fs::copy_file(golden("joystick_tiny"), other);
  both_refuse(edited(dir, "joystick_tiny", [&](hid_t f) {
                const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
                const hsize_t n = 16;
                const hid_t space = H5Screate_simple(1, &n, nullptr);
                H5Pset_virtual(dcpl, space, other.c_str(), "/n_steps", space);
                replace_with(f, "n_steps", 16, dcpl);
                H5Sclose(space);
                H5Pclose(dcpl);
              }),
              dir, "'n_steps' is a virtual dataset");
}

// A config_toml that describes another study than the data: the other scenario, another replicate
// count, other agents, another sweep.
TEST(ForeignContent, AConfigThatDoesNotDescribeTheDataIsRefused) {
  const fs::path dir = results::testing::scratch_dir();
  const std::string joystick = text_attribute(golden("joystick_tiny"), "config_toml");
  const std::string seesaw = text_attribute(golden("seesaw_tiny"), "config_toml");
  const auto with_config = [&](const std::string& text) {
    return edited(dir, "joystick_tiny", [&](hid_t f) { set_text_attribute(f, "config_toml", text); });
  };
  both_refuse(with_config(seesaw), dir, "does not match its own config_toml (study 'seesaw_tiny', scenario seesaw)");
  both_refuse(with_config(replaced_line(joystick, "replicates = 8", "replicates = 4")), dir,
              "dimension 'run' is 16 in the file but 8 by its config");
  both_refuse(with_config(replaced_line(joystick, "name = \"machine\"", "name = \"robot\"")), dir,
              "param_name is [\"machine.theta\"] in the file but [\"robot.theta\"] by its config");
  both_refuse(with_config(replaced_line(joystick, "\"scenario.start\" = [\"fixed\", \"random\"]",
                                        "\"scenario.start\" = [\"random\", \"fixed\"]")),
              dir,
              "sweep axis 'start' is [\"fixed\", \"random\"] in the file but [\"random\", \"fixed\"] by its config");
  both_refuse(with_config(replaced_line(joystick, "seed = 7", "seed = 8")), dir,
              "root attribute 'seed' is 7 in the file but 8 by its config");
  both_refuse(with_config(replaced_line(joystick, "max_updates = 40", "max_updates = 30")), dir,
              "dimension 'update' is 41 in the file but 31 by its config");
  // A scenario this process does not have (a plugin's) is read by its shape, its parameter layout the
  // file's (studies/config/study_shape.hpp): refused when the config's agents do not own the parameters.
  both_refuse(with_config(replaced_line(replaced_line(joystick, "kind = \"joystick\"", "kind = \"unloaded\""),
                                        "name = \"machine\"", "name = \"robot\"")),
              dir, "not <agent>.<parameter> of the agents in [[agents]] order: none for agent \"robot\"");
  both_refuse(with_config(replaced_line(replaced_line(joystick, "kind = \"joystick\"", "kind = \"unloaded\""),
                                        "seed = 7", "seed = 8")),
              dir, "root attribute 'seed' is 7 in the file but 8 by its config");
}

// Damage of every kind gets one answer from both readers: exit 2.
TEST(ForeignContent, EveryDamagedFileIsExit2ForBothReaders) {
  const fs::path dir = results::testing::scratch_dir();
  const std::vector<std::uint8_t> good = read_bytes(golden("joystick_tiny"));
  std::vector<std::string> damaged;
  const auto file = [&](const std::string& name, const std::vector<std::uint8_t>& bytes, bool stamp) {
    const std::string path = (dir / name).string();
    write_bytes(path, bytes);
    if (stamp) results::stamp_file_checksum(path);
    damaged.push_back(path);
  };
  std::vector<std::uint8_t> flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  file("flipped.h5", flipped, false);
  file("truncated.h5", std::vector<std::uint8_t>(good.begin(), good.begin() + static_cast<long>(good.size() / 2)),
       false);
  file("journal.h5", {'H', 'M', 'C', 'O', 'J', 'R', 'N', 'L', 1, 0, 0, 0}, false);
  file("empty.h5", {}, false);
  damaged.push_back(edited(dir, "joystick_tiny", [](hid_t f) {
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    replace_with(f, "n_updates", 16, dcpl);  // float64 where the schema has int32
    H5Pclose(dcpl);
  }, "retyped.h5"));
  damaged.push_back(edited(dir, "joystick_tiny", [](hid_t f) { set_text_attribute(f, "hmco_schema_version", "2"); },
                           "version_text.h5"));
  for (const std::string& path : damaged) {
    const Outcome s = summarize(path), m = merge(path, dir);
    EXPECT_EQ(s.exit_code, 2) << s.err;
    EXPECT_EQ(m.exit_code, 2) << m.err;
  }
}

}  // namespace
}  // namespace hmco

namespace hmco {
namespace {

// The golden files are schema 2: their fixed variables load as the outputs their scenario declares
// (analysis/results/FORMAT.md §4a "Older files"), and the file then matches its own config.
TEST(GoldenSchema2, FixedVariablesLoadAsTheDeclaredOutputs) {
  const std::map<std::string, std::vector<std::string>> expected = {
      {"seesaw_tiny", {"zeta"}}, {"seesaw_duo_tiny", {"zeta"}}, {"joystick_tiny", {}}, {"joystick_fail", {}}};
  for (const auto& [name, outputs] : expected) {
    results::ResultFile f = results::read_results(golden(name));
    EXPECT_EQ(f.schema_version, 2) << name;
    ASSERT_FALSE(f.outputs.empty()) << name << ": every schema-2 file has zeta";
    const std::vector<double> stored = f.output_values[0];  // zeta as the file holds it
    const Study study = config::load_study_text(f.config_toml, {}, name);
    results::adopt_schema2_outputs(f, study);
    std::vector<std::string> names;
    for (const OutputColumn& c : f.outputs) names.push_back(c.name);
    EXPECT_EQ(names, outputs) << name;
    EXPECT_EQ(results::study_mismatch(f, study), "") << name;
    if (!outputs.empty()) {
      EXPECT_EQ(f.outputs[0], output_column(*study_run_outputs(study)[0])) << name << ": the declared description";
      ASSERT_NE(f.output("zeta"), nullptr);
      EXPECT_EQ(std::memcmp(f.output("zeta")->data(), stored.data(), stored.size() * sizeof(double)), 0) << name;
    } else {
      for (double z : stored) EXPECT_TRUE(std::isnan(z)) << name << ": a joystick's dropped zeta was NaN";
    }
  }
}

}  // namespace
}  // namespace hmco
