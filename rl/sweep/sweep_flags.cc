#include "rl/sweep/sweep_flags.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/status_macros.h"
#include "rl/train/connection_flags.h"

namespace gymrpc::sweep {

const char kSweepUsage[] =
    "usage: gymrpc-sweep --env=ID --agent=NAME (--steps=N | --episodes=N) --out=DIR\n"
    "                    [--grid=NAME=VALUES ...] [flags] [--<hyperparameter>=VALUE ...]\n"
    "  --grid=NAME=VALUES      a hyperparameter to sweep (gymrpc-train's name for it) and its\n"
    "                          values: a comma-separated list whose items may be ranges,\n"
    "                          log:A:B:N (N values from A to B, log-spaced) or lin:A:B:N (evenly\n"
    "                          spaced); ';' separates values that are lists themselves\n"
    "                          (--grid='hidden=64,64;128,128'). Repeat for more hyperparameters\n"
    "  --seeds=N               seeds per combination (1): --seed, --seed + 1, ...\n"
    "  --seed=N                the first seed (0)\n"
    "  --baseline=pid|FILE     divide the runs' figures by a baseline's, evaluated on the same\n"
    "                          episodes: the environment in mode=pid, or a saved policy\n"
    "  --out=DIR               runs.csv, runs/, combinations.csv, heatmaps and summary.md; the\n"
    "                          same command again resumes the sweep in DIR: finished runs are\n"
    "                          kept, failed and interrupted ones run again\n"
    "  --resume                the same, but an error when DIR holds no sweep yet\n"
    "  --server=HOST:PORT,...  the gymrpc-servers (127.0.0.1:50051); runs go round-robin\n"
    "  --parallel=N            runs at once (the number of servers)\n"
    "  --auth_token_file, --tls_ca_file, --tls_cert_file, --tls_key_file: as gymrpc-train\n"
    "  --env_kwargs, --max_episode_steps, --tuned, --steps, --episodes, --eval_every\n"
    "  (--steps/20 or --episodes/20, rounded up; 0: none), --eval_episodes (10),\n"
    "  --stop_at_eval_return, --checkpoint_every, --reconnect_seconds:\n"
    "                          each run's, as gymrpc-train's\n"
    "  --plot=false            skip the heatmaps (scripts/plot_sweep.py DIR draws them later)\n"
    "  --python=PATH           the interpreter with matplotlib for the heatmaps\n"
    "  --plot_script=PATH      scripts/plot_sweep.py, when not where the build found it\n"
    "  --progress=auto|on|off  the live progress line (auto: when stderr is a terminal)\n"
    "Every other --name=value is a hyperparameter the runs share (the agent's config field).\n"
    "Exit status: 0 when every run finished, 3 when some failed (runs.csv says why), 1 for an\n"
    "error that stopped the sweep.\n";

namespace {

train::FlagNames ToolFlags() {
  train::FlagNames names;
  names.tool = train::TrainingFlagNames();
  names.tool.merge(train::ConnectionFlagNames());
  names.tool.insert({"grid", "seeds", "parallel", "baseline", "out", "plot", "python",
                     "plot_script", "progress", "resume"});
  names.switches = {"tuned", "plot", "resume"};
  names.repeated = {"grid"};
  return names;
}

std::vector<std::string> SettingsLines(const train::CommandLine& flags, const Grid& grid,
                                       const train::TrainingSettings& settings) {
  std::vector<std::string> lines;
  for (const char* name :
       {"env", "env_kwargs", "max_episode_steps", "agent", "steps", "episodes"}) {
    lines.push_back(absl::StrCat(name, "=", flags.Get(name)));
  }
  // The evaluations the runs get where no flag says (the default cadence, --tuned's), so that a
  // sweep made before a default changed is not resumed with other evaluations. A given flag is
  // written as given, and 10 episodes, the default before and since, as nothing.
  const train::LoopOptions& loop = settings.loop;
  const auto given_or = [&flags](const char* name, const std::string& otherwise) {
    return absl::StrCat(name, "=", flags.Has(name) ? flags.Get(name) : otherwise);
  };
  lines.push_back(given_or(
      "eval_every",
      absl::StrCat(loop.eval_every_steps > 0 ? loop.eval_every_steps : loop.eval_every_episodes)));
  lines.push_back(
      given_or("eval_episodes", loop.eval_episodes == 10 ? "" : absl::StrCat(loop.eval_episodes)));
  lines.push_back(given_or("stop_at_eval_return", loop.stop_at_eval_return
                                                      ? absl::StrCat(*loop.stop_at_eval_return)
                                                      : ""));
  lines.push_back(absl::StrCat("tuned=", flags.Get("tuned", "false")));
  std::vector<std::string> axes;
  for (const GridAxis& axis : grid.axes()) axes.push_back(axis.name);
  lines.push_back(absl::StrCat("grid=", absl::StrJoin(axes, ",")));
  for (const auto& [name, value] : settings.hyperparameters) {
    const bool swept = std::find(axes.begin(), axes.end(), name) != axes.end();
    if (!swept) lines.push_back(absl::StrCat("hyperparameter ", name, "=", value));
  }
  return lines;
}

}  // namespace

absl::StatusOr<SweepFlags> ParseSweepFlags(int argc, char** argv, const std::string& default_python,
                                           const std::string& default_plot_script) {
  ASSIGN_OR_RETURN(const train::CommandLine flags,
                   train::CommandLine::Parse(argc, argv, ToolFlags()));
  ASSIGN_OR_RETURN(train::TrainingSettings settings, train::TrainingSettingsFromFlags(flags));
  if (settings.loop.max_steps == 0 && settings.loop.max_episodes == 0) {
    return absl::InvalidArgumentError("give each run a budget: --steps=N or --episodes=N");
  }
  const std::string out = flags.Get("out");
  if (out.empty()) return absl::InvalidArgumentError("--out=DIR is required");
  ASSIGN_OR_RETURN(const bool resume, flags.GetSwitch("resume"));
  if (resume && !std::filesystem::exists(std::filesystem::path(out) / "settings.txt")) {
    return absl::FailedPreconditionError(absl::StrCat("--resume: no sweep to resume in ", out));
  }
  const std::string progress = flags.Get("progress", "auto");
  if (progress != "auto" && progress != "on" && progress != "off") {
    return absl::InvalidArgumentError("--progress must be auto, on or off");
  }
  ASSIGN_OR_RETURN(const bool plot, flags.GetSwitch("plot"));
  ASSIGN_OR_RETURN(const int64_t seeds, flags.GetInt("seeds", 1));

  std::vector<GridAxis> axes;
  for (const std::string& text : flags.GetAll("grid")) {
    ASSIGN_OR_RETURN(GridAxis axis, ParseGridFlag(text));
    if (flags.hyperparameters().contains(axis.name)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--", axis.name, " is given both as a fixed value and in --grid; give one of them"));
    }
    axes.push_back(std::move(axis));
  }
  ASSIGN_OR_RETURN(Grid grid, Grid::Make(std::move(axes)));
  ASSIGN_OR_RETURN(std::vector<PlannedRun> runs, PlanRuns(grid, seeds, settings.loop.seed));

  ASSIGN_OR_RETURN(client::ChannelOptions channel_options, train::ChannelOptionsFromFlags(flags));
  ASSIGN_OR_RETURN(std::vector<std::string> servers, train::ServersFromFlags(flags));
  ASSIGN_OR_RETURN(const int64_t parallel,
                   flags.GetInt("parallel", static_cast<int64_t>(servers.size())));
  if (parallel < 1) return absl::InvalidArgumentError("--parallel must be at least 1");

  std::set<std::string> fixed;
  for (const auto& [name, value] : flags.hyperparameters()) fixed.insert(name);
  std::vector<std::string> settings_lines = SettingsLines(flags, grid, settings);
  return SweepFlags{
      .settings = std::move(settings),
      .env_kwargs = flags.Get("env_kwargs"),
      .grid = std::move(grid),
      .seeds = seeds,
      .runs = std::move(runs),
      .fixed = std::move(fixed),
      .out = out,
      .servers = std::move(servers),
      .channel_options = std::move(channel_options),
      .parallel = static_cast<int>(parallel),
      .baseline = flags.Get("baseline"),
      .show_progress = progress == "on" || (progress == "auto" && isatty(STDERR_FILENO)),
      .plot = plot || !flags.Has("plot"),
      .python = flags.Get("python", default_python),
      .plot_script = flags.Get("plot_script", default_plot_script),
      .settings_lines = std::move(settings_lines),
  };
}

}  // namespace gymrpc::sweep
