#include "studies/cli/resume_hint.hpp"

namespace hmco::cli {

std::string shell_quote(const std::string& word) {
  const bool safe = !word.empty() && word.find_first_not_of(
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-+=./:,@%") == std::string::npos;
  if (safe) return word;
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string resume_command(const RunArgs& args, const std::string& output) {
  std::string program = args.command_line.substr(0, args.command_line.find(' '));
  if (program.empty()) program = "hmco";
  std::string cmd = shell_quote(program);
  for (const std::string& p : args.plugins) cmd += " --plugin " + shell_quote(p);
  cmd += " run " + shell_quote(args.study_path) + " -o " + shell_quote(output);
  for (const std::string& o : args.overrides) cmd += " --set " + shell_quote(o);
  if (args.seed >= 0) cmd += " --seed " + std::to_string(args.seed);
  if (args.threads > 0) cmd += " --threads " + std::to_string(args.threads);
  if (args.lanes > 0) cmd += " --lanes " + std::to_string(args.lanes);
  if (!args.shard.empty()) cmd += " --shard " + args.shard;
  return cmd + " --resume";
}

}  // namespace hmco::cli
