// `hmco simulate`: a deterministic rollout (no exploration, no human noise) of a seesaw study's cell
// with given gains, for time-response figures (thesis Figs. 5.13, 5.19). CSV to stdout or -o FILE
// (.csv or .h5).
#include <hdf5.h>
#include <hdf5_hl.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/simulate.hpp"
#include "studies/cli/commands.hpp"
#include "studies/config/study_loader.hpp"

namespace hmco::cli {
namespace {

// "kd=6.32" or "machine.kd=6.32" → column of the study's parameter layout.
bool assign_param(const Study& study, const std::string& text, std::vector<double>* theta, std::string* error) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    *error = "--param " + text + ": expected NAME=VALUE";
    return false;
  }
  const std::string name = text.substr(0, eq);
  double value = 0;
  try {
    std::size_t used = 0;
    value = std::stod(text.substr(eq + 1), &used);
    if (used != text.size() - eq - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    *error = "--param " + text + ": value is not a number";
    return false;
  }
  const std::vector<std::string> names = study.param_names();
  int found = -1, matches = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& full = names[i];
    const std::string short_name = full.substr(full.find('.') + 1);
    if (full == name || short_name == name) {
      found = static_cast<int>(i);
      ++matches;
    }
  }
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  if (matches != 1) {
    *error = "--param " + name + (matches == 0 ? " is not a learned parameter" : " is ambiguous") + "; parameters: " + known;
    return false;
  }
  (*theta)[found] = value;
  return true;
}

void write_csv(std::ostream& out, const SeesawRollout& r) {
  out << "time_s,angle_rad,rate_rad_s,torque_Nm,zeta,reward\n";
  char line[256];
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", r.time[k], r.angle[k], r.rate[k],
                  r.torque[k], r.zeta[k], r.reward[k]);
    out << line;
  }
}

bool write_h5(const std::string& path, const SeesawRollout& r) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) return false;
  const hsize_t n = r.time.size();
  bool ok = H5LTmake_dataset_double(file, "time", 1, &n, r.time.data()) >= 0;
  const hid_t time = H5Dopen2(file, "time", H5P_DEFAULT);
  ok = ok && time >= 0 && H5DSset_scale(time, "time") >= 0 && H5LTset_attribute_string(file, "time", "units", "s") >= 0;
  const std::pair<const char*, const std::vector<double>*> columns[] = {
      {"angle", &r.angle}, {"rate", &r.rate}, {"torque", &r.torque}, {"zeta", &r.zeta}, {"reward", &r.reward}};
  const char* units[] = {"rad", "rad/s", "N m", "1", "1"};
  for (int c = 0; c < 5 && ok; ++c) {
    ok = H5LTmake_dataset_double(file, columns[c].first, 1, &n, columns[c].second->data()) >= 0 &&
         H5LTset_attribute_string(file, columns[c].first, "units", units[c]) >= 0;
    const hid_t ds = H5Dopen2(file, columns[c].first, H5P_DEFAULT);
    ok = ok && ds >= 0 && H5DSattach_scale(ds, time, 0) >= 0;
    if (ds >= 0) H5Dclose(ds);
  }
  if (time >= 0) H5Dclose(time);
  return H5Fclose(file) >= 0 && ok;
}

}  // namespace

int simulate_command(const SimulateArgs& args) {
  Study study;
  try {
    study = config::load_study_file(args.study_path, args.overrides);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "hmco simulate: %s\n", e.what());
    return kExitUsage;
  }
  if (args.cell < 0 || args.cell >= static_cast<int>(study.cells.size())) {
    std::fprintf(stderr, "hmco simulate: --cell %d out of range: allowed [0, %zu]\n", args.cell, study.cells.size() - 1);
    return kExitUsage;
  }
  const CellOptions& cell = study.cells[args.cell];
  if (cell.scenario != ScenarioKind::kSeesaw) {
    std::fprintf(stderr, "hmco simulate: only seesaw studies have a deterministic time response\n");
    return kExitUsage;
  }
  std::vector<double> theta;
  for (const AgentOptions& a : cell.agents) theta.insert(theta.end(), a.init.begin(), a.init.end());
  for (const std::string& p : args.params) {
    std::string error;
    if (!assign_param(study, p, &theta, &error)) {
      std::fprintf(stderr, "hmco simulate: %s\n", error.c_str());
      return kExitUsage;
    }
  }
  const int steps = args.steps > 0 ? args.steps : cell.learning.horizon;
  const double angle0 = args.angle0_set ? args.angle0
                        : cell.seesaw.start == StartMode::kFixed ? cell.seesaw.angle0 : cell.seesaw.angle0_max;
  const SeesawRollout rollout = simulate_seesaw(cell, theta, steps, angle0);
  if (args.output.empty()) {
    std::ostringstream out;
    write_csv(out, rollout);
    std::fputs(out.str().c_str(), stdout);
    return kExitOk;
  }
  const bool h5 = args.output.size() > 3 && args.output.compare(args.output.size() - 3, 3, ".h5") == 0;
  bool ok;
  if (h5) {
    ok = write_h5(args.output, rollout);
  } else {
    std::ofstream out(args.output);
    write_csv(out, rollout);
    ok = static_cast<bool>(out);
  }
  if (!ok) {
    std::fprintf(stderr, "hmco simulate: cannot write %s\n", args.output.c_str());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace hmco::cli
