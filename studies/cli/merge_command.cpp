// `hmco merge`: the shard files of one study (`hmco run --shard I/N`) joined into one result file.
// Runs are copied, not recomputed; a run's data depend only on (config, seed, run index), so the
// merged file equals an unsharded run of the study, dataset for dataset.
#include <cstdio>
#include <filesystem>

#include "analysis/results/result_reader.hpp"
#include "analysis/results/result_salvage.hpp"
#include "analysis/results/result_writer.hpp"
#include "studies/cli/commands.hpp"
#include "studies/config/study_loader.hpp"

namespace hmco::cli {

int merge_command(const MergeArgs& args) {
  if (std::filesystem::exists(args.output) && !args.overwrite) {
    std::fprintf(stderr, "hmco merge: %s exists; pass --overwrite to replace it\n", args.output.c_str());
    return kExitUsage;
  }
  std::vector<results::PartialInfo> infos;
  try {
    for (const std::string& path : args.inputs) infos.push_back(results::inspect_partial(path));
  } catch (const results::FormatError& e) {
    std::fprintf(stderr, "hmco merge: %s\n", e.what());
    return kExitUsage;
  }
  for (std::size_t i = 1; i < infos.size(); ++i) {
    if (infos[i].config_toml != infos[0].config_toml || infos[i].version != infos[0].version) {
      std::fprintf(stderr, "hmco merge: %s and %s are not shards of the same study run by the same hmco version\n",
                   args.inputs[0].c_str(), args.inputs[i].c_str());
      return kExitUsage;
    }
  }
  Study study;
  try {
    study = config::load_study_text(infos[0].config_toml, {}, args.inputs[0]);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "hmco merge: the config stored in %s does not load: %s\n", args.inputs[0].c_str(), e.what());
    return kExitUsage;
  }
  results::RunMetadata meta;
  meta.version = HMCO_VERSION;
  meta.git_commit = HMCO_GIT_COMMIT;
  meta.command_line = args.command_line;
  try {
    results::ResultWriter writer(args.output, study, meta);
    for (std::size_t i = 0; i < args.inputs.size(); ++i) {
      const std::string& path = args.inputs[i];
      const results::SalvageReport report = results::salvage_runs(path, study, [&](RunRecord&& rec) {
        if (writer.received(rec.spec.run))
          throw std::runtime_error("run " + std::to_string(rec.spec.run) + " is in two shards (again in " + path + ")");
        writer.write(std::move(rec));
      });
      for (const std::string& p : report.problems) std::fprintf(stderr, "hmco merge: %s: unreadable: %s\n", path.c_str(), p.c_str());
      meta.env_steps += report.env_steps;
      meta.wall_seconds += infos[i].wall_seconds;
    }
    writer.finish(meta);
    std::fprintf(stderr, "hmco merge: wrote %s (%lld runs from %zu files)\n", args.output.c_str(),
                 static_cast<long long>(writer.runs_received()), args.inputs.size());
  } catch (const results::FormatError& e) {
    std::fprintf(stderr, "hmco merge: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hmco merge: %s\n", e.what());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace hmco::cli
