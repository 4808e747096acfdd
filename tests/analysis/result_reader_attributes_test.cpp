// The reader's checks of what the schema fixes besides shapes and types (FORMAT.md,
// analysis/results/variable_attributes.hpp): the attributes of each variable, the values of the
// dimension scales, episode_return only with its dimension, the fill values of pending runs. Each
// crafted file (re-stamped, so the check behind the checksum is what is tested) is refused by
// read_results and by check_results, which reads the runs a block at a time, with the same message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "analysis/results/file_checksum.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/results/result_writer.hpp"
#include "tests/analysis/crafted_files.hpp"
#include "tests/analysis/sample_results.hpp"
#include "tests/analysis/scratch_dir.hpp"

namespace hmco::results {
namespace {

using ::testing::HasSubstr;

std::string write_valid(const std::filesystem::path& dir, bool episodes = true) {
  const Study study = testing::sample_study(episodes);
  const std::string path = (dir / "valid.h5").string();
  std::filesystem::remove(path);
  ResultWriter writer(path, study, testing::sample_metadata());
  for (std::int64_t run = 0; run < study.num_runs(); ++run) writer.write(testing::sample_record(study, run));
  writer.finish(testing::sample_metadata());
  return path;
}

template <class Read>
std::string format_error(Read read) {
  try {
    read();
  } catch (const FormatError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "(no exception)";
}

// The message of read_results; check_results must give the same one.
std::string refused(const std::string& path) {
  const std::string read = format_error([&] { (void)read_results(path); });
  EXPECT_EQ(read, format_error([&] { (void)check_results(path); }));
  return read;
}

// `edit` on the open dataset `name` (or the file for "/"), then the checksum re-stamped.
void edit(const std::string& path, const char* name, const std::function<void(hid_t)>& change) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t object = H5Oopen(file, name, H5P_DEFAULT);
  ASSERT_GE(object, 0);
  change(object);
  H5Oclose(object);
  ASSERT_GE(H5Fclose(file), 0);
  stamp_file_checksum(path);
}

void set_attribute(hid_t object, const char* name, hid_t type, std::vector<hsize_t> dims, const void* value) {
  if (H5Aexists(object, name) > 0) H5Adelete(object, name);
  const hid_t space = dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t a = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(a, 0);
  ASSERT_GE(H5Awrite(a, type, value), 0);
  H5Aclose(a);
  H5Sclose(space);
}

void set_text(hid_t object, const char* name, const char* text) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  set_attribute(object, name, type, {}, &text);
  H5Tclose(type);
}

TEST(ResultReaderAttributes, EachAttributeTheSchemaFixes) {
  const auto dir = testing::scratch_dir();
  const double two = 2.0, zero = 0.0;
  const std::int8_t minus_one = -1;
  const std::int8_t seven_flags[6] = {-1, 0, 1, 2, 3, 7};
  const double float_flags[5] = {-1, 0, 1, 2, 3};
  struct Case {
    const char* variable;
    std::function<void(hid_t)> change;
    const char* expected;
  };
  const Case cases[] = {
      {"zeta", [&](hid_t d) { set_attribute(d, "scale_factor", H5T_NATIVE_DOUBLE, {}, &two); },
       "variable 'zeta' has attribute 'scale_factor', which the schema does not have"},
      {"theta_final", [&](hid_t d) { set_attribute(d, "add_offset", H5T_NATIVE_DOUBLE, {}, &two); },
       "variable 'theta_final' has attribute 'add_offset'"},
      {"n_updates", [&](hid_t d) { set_text(d, "_Unsigned", "true"); }, "variable 'n_updates' has attribute '_Unsigned'"},
      {"theta", [&](hid_t d) { set_attribute(d, "_FillValue", H5T_NATIVE_DOUBLE, {}, &zero); },
       "variable 'theta' has a _FillValue other than the schema's (nan)"},
      {"n_loop_episodes", [&](hid_t d) { H5Adelete(d, "_FillValue"); },
       "variable 'n_loop_episodes' lacks its _FillValue attribute (-1)"},
      {"status", [&](hid_t d) { set_attribute(d, "_FillValue", H5T_NATIVE_INT8, {}, &minus_one); },
       "variable 'status' has a _FillValue attribute, which the schema does not have"},
      {"param_name", [&](hid_t d) { set_attribute(d, "_FillValue", H5T_NATIVE_INT8, {}, &minus_one); },
       "variable 'param_name' has a _FillValue attribute"},
      {"n_steps", [&](hid_t d) { set_text(d, "units", "seconds"); },
       "variable 'n_steps' has units 'seconds', which the schema does not give it"},
      {"theta", [&](hid_t d) { set_text(d, "units", "m"); }, "variable 'theta' has units 'm', expected 'engine units"},
      {"status", [&](hid_t d) { set_attribute(d, "flag_values", H5T_NATIVE_INT8, {6}, seven_flags); },
       "variable 'status': flag_values are not the schema's -1..3"},
      {"status", [&](hid_t d) { set_attribute(d, "flag_values", H5T_NATIVE_DOUBLE, {5}, float_flags); },
       "variable 'status': flag_values are not the schema's -1..3"},
      {"status", [&](hid_t d) { set_text(d, "flag_meanings", "pending ok max_updates budget diverged"); },
       "variable 'status': flag_meanings 'pending ok max_updates budget diverged' are not the schema's 'pending "
       "converged max_updates budget diverged'"},
      {"status", [&](hid_t d) { H5Adelete(d, "flag_meanings"); },
       "variable 'status' lacks its flag_values / flag_meanings attributes"},
  };
  for (const Case& c : cases) {
    const std::string path = write_valid(dir);
    edit(path, c.variable, c.change);
    EXPECT_THAT(refused(path), HasSubstr(path + ": " + c.expected)) << c.variable;
  }
}

TEST(ResultReaderAttributes, DimensionScalesHoldTheirIndices) {
  const auto dir = testing::scratch_dir();
  for (const char* dim : {"run", "update", "episode"}) {
    const std::string path = write_valid(dir);
    ASSERT_NO_THROW(testing::overwrite_element(path, dim, 2, 7));
    EXPECT_THAT(refused(path), HasSubstr(path + ": dimension '" + dim + "' holds 7 at index 2, expected 0..")) << dim;
  }
}

// A dimension whose CLASS attribute is not the string DIMENSION_SCALE (a number, another string,
// none) is refused, and the refusal leaves no HDF5 object open (libhdf5's H5DSis_scale leaked the
// attribute and its type on a numeric CLASS).
TEST(ResultReaderAttributes, ADimensionThatIsNotAScaleIsRefusedWithoutLeaking) {
  const auto dir = testing::scratch_dir();
  const double number = 3.0;
  const std::vector<std::function<void(hid_t)>> changes = {
      [&](hid_t run) { set_attribute(run, "CLASS", H5T_NATIVE_DOUBLE, {}, &number); },
      [&](hid_t run) { H5Adelete(run, "CLASS"); },
      [&](hid_t run) {
        const hid_t type = H5Tcopy(H5T_C_S1);
        H5Tset_size(type, 6);
        set_attribute(run, "CLASS", type, {}, "SCALE");
        H5Tclose(type);
      },
  };
  for (std::size_t i = 0; i < changes.size(); ++i) {
    const std::string path = write_valid(dir);
    edit(path, "run", changes[i]);
    EXPECT_THAT(refused(path), HasSubstr(path + ": 'run' is not a dimension scale")) << i;
    EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0) << i;
  }
}

TEST(ResultReaderAttributes, EpisodeReturnOnlyWithItsDimension) {
  const std::string path = write_valid(testing::scratch_dir());
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Ldelete(file, "episode", H5P_DEFAULT), 0);
  ASSERT_GE(H5Fclose(file), 0);
  stamp_file_checksum(path);
  EXPECT_THAT(refused(path), HasSubstr(path + ": variable 'episode_return' exists but dimension 'episode' does not"));
}

// A pending run (status -1) holds its values or -1 in its indices and counts, nothing else.
TEST(ResultReaderAttributes, PendingRunsHoldValuesOrTheFill) {
  const auto dir = testing::scratch_dir();
  struct Case {
    const char* variable;
    double value;
    const char* expected;
  };
  const Case cases[] = {
      {"_nc4_non_coord_cell", 5, "variable 'cell' is 5 at pending run 3: neither -1 (not written) nor run // replicates"},
      {"replicate", 2, "variable 'replicate' is 2 at pending run 3: neither -1"},
      {"n_updates", -7, "variable 'n_updates' is -7 at pending run 3, outside -1..4"},
      {"n_steps", -2, "variable 'n_steps' is -2 at pending run 3, below the fill value -1"},
  };
  for (const Case& c : cases) {
    const std::string path = write_valid(dir);
    ASSERT_NO_THROW(testing::overwrite_element(path, "status", 3, -1));
    ASSERT_NO_THROW(testing::overwrite_element(path, c.variable, 3, -1));  // the fill: accepted
    EXPECT_EQ(refused(path), "(no exception)") << c.variable << " = -1";
    ASSERT_NO_THROW(testing::overwrite_element(path, c.variable, 3, c.value));
    EXPECT_THAT(refused(path), HasSubstr(path + ": " + c.expected)) << c.variable;
  }
}

// check_results holds a block of runs at a time and returns the structure without runs.
TEST(ResultReaderAttributes, CheckResultsKeepsTheStructureOnly) {
  const std::string path = write_valid(testing::scratch_dir());
  const ResultFile read = read_results(path), checked = check_results(path);
  EXPECT_EQ(checked.runs, read.runs);
  EXPECT_EQ(checked.param_names, read.param_names);
  EXPECT_EQ(checked.outputs, read.outputs);
  EXPECT_TRUE(checked.theta.empty() && checked.status.empty() && checked.output_values.empty());
}

// runs = false (hmco.load's open, which checks the values when they are read): the structure is
// checked as always, no run's value is.
TEST(ResultReaderAttributes, CheckResultsWithoutRunsChecksTheStructureAlone) {
  const auto dir = testing::scratch_dir();
  const ReadOptions structure{.runs = false};
  for (const auto& [variable, value] : {std::pair{"theta", std::nan("")}, std::pair{"status", 7.0},
                                        std::pair{"n_updates", 1e6}, std::pair{"_nc4_non_coord_cell", 99.0}}) {
    const std::string path = write_valid(dir);
    ASSERT_NO_THROW(testing::overwrite_element(path, variable, 0, value));
    EXPECT_NE(refused(path), "(no exception)") << variable;
    EXPECT_EQ(format_error([&] { (void)check_results(path, structure); }), "(no exception)") << variable;
  }
  const std::string path = write_valid(dir);
  edit(path, "theta", [](hid_t theta) { ASSERT_GE(H5Adelete(theta, "_FillValue"), 0); });
  EXPECT_THAT(format_error([&] { (void)check_results(path, structure); }),
              HasSubstr(path + ": variable 'theta'"));
}

}  // namespace
}  // namespace hmco::results
