#pragma once
// Acting on a study while it runs (signal it, contend for its output, read its journal) without
// depending on the machine's speed: wait until its journal holds some runs (read with
// scan_journal, never racing the writer), act, and if the study had already ended by then, try
// again at the next, slower pace (study_fixtures.hpp steady_paces).
#include <fstream>
#include <functional>
#include <optional>

#include "tests/reliability/study_fixtures.hpp"

namespace hmco::reliability {

struct Attempt {
  Pace pace;
  Outcome outcome;         // of the study's process
  std::int64_t seen = 0;   // runs in its journal just before `act`
};

// Starts `argv`; once the journal holds `min_runs` runs calls act(child), then waits for the child.
// nullopt if the study ended (exit 0) before or while acting: the caller retries slower.
inline std::optional<Attempt> act_when_journal_holds(const Pace& pace, const std::vector<std::string>& argv,
                                                     const fs::path& dir, const fs::path& journal, std::int64_t min_runs,
                                                     const std::function<void(Child&)>& act, const std::string& log) {
  Child child(argv, dir, log);
  if (!wait_for_journal_runs(journal, min_runs, child)) {
    const Outcome o = child.wait();
    if (o.code != 0) return Attempt{pace, o, -1};  // it failed on its own: the caller reports that
    return std::nullopt;
  }
  Attempt a{pace, {}, journal_runs(journal)};
  act(child);
  a.outcome = child.wait();
  if (a.outcome.code == 0) return std::nullopt;
  return a;
}

// Deletes every file of output `out` (between attempts).
inline void remove_output(const fs::path& out) {
  for (const char* suffix : {"", ".partial", ".building", ".lock"}) fs::remove(out.string() + suffix);
}

// A fresh `hmco run` of the study at each steady pace in turn, acted on once its journal holds
// `min_runs` runs, until one is caught before its end. nullopt if every pace ended first.
inline std::optional<Attempt> interrupt_mid_study(const fs::path& dir, const fs::path& out,
                                                  const std::function<void(Child&)>& act, std::int64_t min_runs = 20) {
  for (const Pace& pace : steady_paces()) {
    remove_output(out);
    std::optional<Attempt> a =
        act_when_journal_holds(pace, hmco_run(pace, out, {}, "0.2"), dir, journal_of(out), min_runs, act, "interrupted");
    if (a) return a;
  }
  return std::nullopt;
}

// True while `sig` sent to the process `pid` waits to be delivered (/proc/<pid>/status ShdPnd).
inline bool signal_pending(pid_t pid, int sig) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("ShdPnd:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1;
  return false;
}

}  // namespace hmco::reliability
