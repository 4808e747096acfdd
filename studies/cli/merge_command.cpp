// `hmco merge`: the shard files of one study (`hmco run --shard I/N`) joined into one result file.
// Runs are copied, not recomputed; a run's data depend only on (config, seed, run index), so the
// merged file equals an unsharded run of the study, dataset for dataset.
//
// Data safety: the output is claimed (analysis/results/output_claim.hpp: checked and locked) before
// anything is read (it may not be one of the inputs or another output's working file, nor exist
// without --overwrite); every input is verified (checksum, schema, its structure against the study,
// every run's values) as it is copied, and parsed only in a reader process
// (analysis/results/reader_process.hpp), so a crafted input is an error, never a crash; the merged
// file is built as OUT.h5.building and renamed into place only when complete,
// and deleted on any failure, so a failed merge leaves nothing behind.
#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "analysis/results/output_claim.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/results/result_records.hpp"
#include "analysis/results/result_writer.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/precision_rounds.hpp"
#include "studies/cli/stored_study.hpp"
#include "studies/config/study_loader.hpp"
#include "studies/cli/build_info.hpp"

namespace hmco::cli {

int merge_command(const MergeArgs& args) {
  // The writer's chunk buffers are allocated and freed chunk after chunk; with a 64 MiB pad at the
  // heap top glibc keeps them instead of returning the pages and faulting them in again (merge of a
  // 100 MB file: 45 000 page faults fewer, a fifth of the CPU time).
  ::mallopt(M_TOP_PAD, 64 << 20);
  std::unique_ptr<results::OutputClaim> claim;
  try {
    std::vector<results::OutputInput> inputs;
    for (const std::string& path : args.inputs) inputs.push_back({path, ""});
    claim = std::make_unique<results::OutputClaim>(
        results::OutputRequest{args.output, "-o", inputs, args.overwrite, args.command_line});
  } catch (const results::UsageError& e) {
    std::fprintf(stderr, "hmco merge: %s\n", e.what());
    return kExitUsage;
  }
  const results::OutputFiles& files = claim->files();
  std::vector<results::ResultInfo> infos;
  try {
    for (const std::string& path : args.inputs) infos.push_back(results::inspect_result(path));
  } catch (const results::FormatError& e) {
    std::fprintf(stderr, "hmco merge: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hmco merge: %s (nothing was written)\n", e.what());
    return kExitFailure;
  }
  for (std::size_t i = 1; i < infos.size(); ++i) {
    if (infos[i].config_toml != infos[0].config_toml || infos[i].version != infos[0].version) {
      std::fprintf(stderr, "hmco merge: %s and %s are not shards of the same study run by the same hmco version\n",
                   args.inputs[0].c_str(), args.inputs[i].c_str());
      return kExitUsage;
    }
  }
  Study study;
  try {  // a plugin's scenario not loaded: the shape its config states, with the first file's parameters
    const ParamLayout params{infos[0].param_names, infos[0].param_units,
                             infos[0].schema_version >= 3 ? infos[0].outputs : std::vector<OutputColumn>{}};
    study = stored_study(infos[0].config_toml, args.inputs[0], "file", &params);
  } catch (const results::FormatError& e) {
    std::fprintf(stderr, "hmco merge: %s\n", e.what());
    return kExitUsage;
  }
  results::RunMetadata meta;
  meta.version = HMCO_VERSION;
  meta.git_commit = git_commit();
  meta.command_line = args.command_line;
  try {
    claim->remove_leftover(files.building);
    // A precision study: the cells' counts come first (the ragged file is laid out by them), from
    // the precision rule fed every shard's runs — what each shard decided, checked to be complete.
    std::unique_ptr<PrecisionRounds> precision;
    std::vector<std::int64_t> cell_first;
    if (study.precise()) {
      precision = std::make_unique<PrecisionRounds>(study, 0, static_cast<std::int64_t>(study.cells.size()));
      for (const std::string& path : args.inputs)
        results::for_each_record(path, study, [&](RunRecord&& rec) {
          if (!precision->add(rec))
            throw results::FormatError("run " + std::to_string(rec.spec.run) + " (cell " + std::to_string(rec.spec.cell) +
                                       ", replicate " + std::to_string(rec.spec.replicate) + ") is in two shards (again in " +
                                       path + ")");
        });
      if (const std::vector<std::int64_t> missing = precision->next_runs(); !missing.empty())
        throw results::FormatError("the shards do not hold every run their precision rule needs (first missing: cell " +
                                   std::to_string(missing.front() / study.replicates) + ", replicate " +
                                   std::to_string(missing.front() % study.replicates) + "): a shard is missing");
      cell_first = precision->outcome().first_runs();
    }
    results::ResultWriter writer(files.building, study, meta, precision ? &precision->outcome() : nullptr);
    for (std::size_t i = 0; i < args.inputs.size(); ++i) {
      const std::string& path = args.inputs[i];
      const results::RecordsReport report = results::for_each_record(path, study, [&](RunRecord&& rec) {
        if (precision) rec.spec.run = cell_first[static_cast<std::size_t>(rec.spec.cell)] + rec.spec.replicate;
        if (writer.received(rec.spec.run))
          throw results::FormatError("run " + std::to_string(rec.spec.run) + " is in two shards (again in " + path + ")");
        writer.write(std::move(rec));
      });
      meta.env_steps += report.env_steps;
      meta.wall_seconds += infos[i].wall_seconds;
    }
    writer.finish(meta);
    claim->created(files.building, writer.file_id());
    claim->publish();
    std::fprintf(stderr, "hmco merge: wrote %s (%lld runs from %zu files)\n", args.output.c_str(),
                 static_cast<long long>(writer.runs_received()), args.inputs.size());
  } catch (const results::FormatError& e) {
    claim->discard(files.building);
    std::fprintf(stderr, "hmco merge: %s\n", e.what());
    return kExitUsage;
  } catch (const results::UsageError& e) {
    claim->discard(files.building);
    std::fprintf(stderr, "hmco merge: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    claim->discard(files.building);
    std::fprintf(stderr, "hmco merge: %s (nothing was written; the inputs are unchanged)\n", e.what());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace hmco::cli
