#include "studies/cli/checked_result.hpp"

#include <string_view>
#include <vector>

#include "analysis/results/reader_process.hpp"
#include "analysis/results/study_match.hpp"
#include "studies/cli/stored_study.hpp"

namespace hmco::cli {

namespace {

// The checks of a read file that need only its structure: its stored config and the study it describes.
void check_against_config(results::ResultFile& file, const std::string& path) {
  // A schema-2 file's fixed variables are no plugin's outputs (adopt_schema2_outputs drops them).
  const ParamLayout params{file.param_names, file.param_units,
                           file.schema_version >= 3 ? file.outputs : std::vector<OutputColumn>{}};
  const Study study = stored_study(file.config_toml, path, "file", &params);
  results::adopt_schema2_outputs(file, study);  // a schema-2 file: its outputs under their declared names
  results::check_matches_study(file, study);
}

}  // namespace

results::ResultFile read_checked_result(const std::string& path, const results::ReadOptions& read) {
  results::ResultFile file = results::read_results(path, read);
  check_against_config(file, path);
  return file;
}

void check_result_file(const std::string& path, const results::ReadOptions& read) {
  results::in_reader_process(
      path,
      [&](const results::SendToParent&) {
        results::ResultFile file = results::check_results(path, read);
        check_against_config(file, path);
      },
      [](std::string_view) {});
}

}  // namespace hmco::cli
