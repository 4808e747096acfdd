// write_sample_results OUT.h5 [THREADS ORDER_SEED] — writes the sample study of sample_results.hpp
// to OUT.h5, runs in an order shuffled by ORDER_SEED (default 7), `threads` attribute THREADS
// (default 2). tests/python checks the file's NetCDF/xarray view, and that two files differing
// only in threads and arrival order hold identical datasets.
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include "analysis/results/result_writer.hpp"
#include "tests/analysis/sample_results.hpp"

int main(int argc, char** argv) {
  if (argc != 2 && argc != 4) {
    std::cerr << "usage: write_sample_results OUT.h5 [THREADS ORDER_SEED]\n";
    return 2;
  }
  using namespace hmco::results;
  try {
    const hmco::Study study = testing::sample_study();
    RunMetadata meta = testing::sample_metadata();
    const std::uint64_t order_seed = argc == 4 ? std::stoull(argv[3]) : 7;
    if (argc == 4) meta.threads = std::stoi(argv[2]);
    // The writer never replaces a file; this test tool regenerates its output on every ctest run.
    std::filesystem::remove(argv[1]);
    ResultWriter writer(argv[1], study, meta);
    for (std::int64_t run : testing::shuffled_runs(study.num_runs(), order_seed))
      writer.write(testing::sample_record(study, run));
    meta.wall_seconds = 1.5;
    meta.env_steps = 12345;
    writer.finish(meta);
  } catch (const std::exception& e) {
    std::cerr << "write_sample_results: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
