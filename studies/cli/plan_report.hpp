#pragma once
// What `hmco plan` prints, as text, so that hmco.Study.plan() (studies/python) shows the same.
#include <string>

#include "engine/study.hpp"

namespace hmco::cli {

// Σ over cells of replicates × episode bound × horizon: the env-step bound `hmco plan` prints.
double env_step_bound(const Study& study);

// The grid (config::plan_text), the memory and disk bounds of a run with the default threads and
// lanes against what this machine and `directory` (where the output would go) have now, and how to
// size a cluster job.
std::string plan_report(const Study& study, const std::string& directory);

// The working directory (where `hmco run` writes by default), "." if it cannot be read.
std::string working_directory();

}  // namespace hmco::cli
