// gymrpc-sweep: a grid of trainings, such as the 25 that *Reinforcement Learning for Control of
// Mechatronic Systems* (master's thesis, Università Politecnica delle Marche, with Siemens Digital
// Industries Software), section 3.1.3, ran one by one for its heatmaps, in one command: every
// combination of the --grid values times every seed, trained concurrently over one or more
// gymrpc-servers, each evaluated on the same episodes, and drawn as heatmaps of the maximum and
// mean evaluation return (divided by a baseline's with --baseline).
//
//   gymrpc-sweep --server=HOST:PORT --env=PendulumCart-v0 --env_kwargs=mode=residual
//                --agent=q_learning --grid=epsilon_decay=log:1e-3:1e-1:5
//                --grid=learning_rate_decay=log:1e-4:1e-2:5 --episodes=100 --baseline=pid
//                --out=DIR
//
// Writes DIR/runs.csv (runs_csv.h), DIR/runs/<run>/ (gymrpc-train's files and final_eval.csv),
// DIR/combinations.csv and DIR/baseline.csv (combinations.h), the heatmaps
// (scripts/plot_sweep.py: DIR/heatmap_*.png with their numbers in DIR/heatmap_*.csv) and
// DIR/summary.md. The same command again resumes: finished runs are kept, failed ones and those
// an interruption cut short run again (the latter from their last checkpoint).
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client_cpp/channel.h"
#include "client_cpp/remote_env.h"
#include "common/atomic_file.h"
#include "common/status_macros.h"
#include "rl/sweep/baseline.h"
#include "rl/sweep/combinations.h"
#include "rl/sweep/evaluation_file.h"
#include "rl/sweep/hyperparameter_check.h"
#include "rl/sweep/runs_csv.h"
#include "rl/sweep/scheduler.h"
#include "rl/sweep/summary.h"
#include "rl/sweep/sweep_directory.h"
#include "rl/sweep/sweep_flags.h"
#include "rl/sweep/sweep_progress.h"
#include "rl/sweep/train_sweep_run.h"
#include "rl/train/tool_main.h"

extern char** environ;

namespace gymrpc::sweep {
namespace {

using Channels = std::vector<std::shared_ptr<grpc::Channel>>;

// Before any run: the spaces of the environment (one made on the first server), the
// hyperparameter names, and the baseline, evaluated with an agent of the first valid
// combination (it plays the PID's ignored actions, or holds the policy).
absl::StatusOr<std::optional<Baseline>> CheckBeforeAnyRun(const SweepFlags& sweep,
                                                          const Channels& channels) {
  const train::TrainingSettings& settings = sweep.settings;
  ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteEnv> probe,
                   client::RemoteEnv::Make(channels[0], settings.env_id, settings.env_kwargs,
                                           settings.make_options));
  ASSIGN_OR_RETURN(const int64_t valid,
                   CheckHyperparameters(settings, sweep.grid, sweep.fixed,
                                        probe->observation_space(), probe->action_space()));
  if (sweep.baseline.empty()) return std::nullopt;
  const PlannedRun first{.name = "baseline",
                         .combination = valid,
                         .values = sweep.grid.Combination(valid),
                         .seed = settings.loop.seed};
  ASSIGN_OR_RETURN(Baseline baseline,
                   EvaluateBaseline(sweep.baseline, channels[0],
                                    SettingsOfRun(settings, sweep.grid, first, "")));
  std::cerr << "gymrpc-sweep: baseline " << baseline.name << ": mean return "
            << baseline.evaluation.mean_return << ", max " << baseline.max_return << " over "
            << baseline.evaluation.returns.size() << " episodes\n";
  return baseline;
}

std::string RunLine(int64_t number, int64_t total, const RunRecord& record) {
  std::string line = absl::StrCat("gymrpc-sweep: [", number, "/", total, "] ", record.run, " on ",
                                  record.server, ": ");
  if (!record.ok) return absl::StrCat(line, "FAILED: ", record.message);
  return absl::StrCat(
      line, absl::StrFormat("eval mean_return=%.6g max=%.6g after %d episodes, %d steps, in %.1f s",
                            record.eval_mean_return, record.eval_max_return, record.episodes,
                            record.steps, record.wall_seconds));
}

// Trains the runs of `pending`, recording each in `runs_csv` and `records` as it ends.
absl::Status RunPending(const SweepFlags& sweep, const Channels& channels,
                        const SweepDirectory& directory, RunsCsv& runs_csv,
                        const std::vector<const PlannedRun*>& pending,
                        std::map<std::string, RunRecord>& records) {
  const auto total = static_cast<int64_t>(pending.size());
  std::mutex mu;
  absl::Status append_error;
  SweepProgress progress(total, sweep.show_progress);
  RunInParallel(
      total, sweep.parallel, static_cast<int>(sweep.servers.size()),
      [&](int64_t job, int server) {
        const PlannedRun& run = *pending[static_cast<size_t>(job)];
        const auto s = static_cast<size_t>(server);
        progress.RunStarted();
        const RunRecord record = TrainSweepRun(
            channels[s], sweep.servers[s],
            SettingsOfRun(sweep.settings, sweep.grid, run, directory.RunDir(run.name)), run,
            [&](const absl::Status& failure) {
              progress.Log(absl::StrCat("gymrpc-sweep: ", run.name, ": ", failure.ToString(),
                                        "; making the environment again"));
            });
        const absl::Status appended = runs_csv.Append(record);
        std::lock_guard<std::mutex> lock(mu);
        if (!appended.ok() && append_error.ok()) append_error = appended;
        records[run.name] = record;
        progress.RunEnded(record.ok, RunLine(job + 1, total, record));
      },
      [&] { progress.Tick(); });
  return append_error;
}

// combinations.csv, and the baseline's files (or none, so that no ratio to an earlier
// invocation's baseline stays behind).
absl::Status WriteFigures(const SweepFlags& sweep, const SweepDirectory& directory,
                          const std::vector<CombinationFigures>& combinations,
                          const std::optional<Baseline>& baseline) {
  RETURN_IF_ERROR(WriteCombinationsFile(directory.Path("combinations.csv"), sweep.grid,
                                        combinations, baseline ? &*baseline : nullptr));
  const std::string baseline_dir = directory.RunDir("baseline");
  if (!baseline) {
    std::error_code ignored;
    std::filesystem::remove(directory.Path("baseline.csv"), ignored);
    std::filesystem::remove_all(baseline_dir, ignored);
    return absl::OkStatus();
  }
  RETURN_IF_ERROR(WriteBaselineFile(directory.Path("baseline.csv"), *baseline));
  std::error_code error;
  std::filesystem::create_directories(baseline_dir, error);
  if (error) return absl::UnavailableError(absl::StrCat("cannot create ", baseline_dir));
  return WriteEvaluationFile((std::filesystem::path(baseline_dir) / "final_eval.csv").string(),
                             baseline->evaluation, sweep.settings.loop.final_eval_seed);
}

// Runs `args` and waits: OK on exit code 0.
absl::Status RunProgram(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (const int error = posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
      error != 0) {
    return absl::UnavailableError(absl::StrCat("cannot run ", args[0], ": ", strerror(error)));
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return absl::OkStatus();
  return absl::InternalError(absl::StrCat(absl::StrJoin(args, " "), " ended with ",
                                          WIFEXITED(status)
                                              ? absl::StrCat("exit code ", WEXITSTATUS(status))
                                              : absl::StrCat("signal ", WTERMSIG(status))));
}

// The heatmaps scripts/plot_sweep.py wrote into `dir`, by name.
std::vector<std::string> Heatmaps(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("heatmap_", 0) == 0 && entry.path().extension() == ".png") names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

SweepReport MakeReport(const SweepFlags& sweep, std::vector<CombinationFigures> combinations,
                       const std::map<std::string, RunRecord>& records) {
  const train::TrainingSettings& settings = sweep.settings;
  SweepReport report;
  report.env_id = settings.env_id;
  report.env_kwargs = sweep.env_kwargs;
  report.agent = settings.agent;
  report.fixed_hyperparameters = settings.hyperparameters;
  for (const GridAxis& axis : sweep.grid.axes()) report.fixed_hyperparameters.erase(axis.name);
  report.budget = settings.loop.max_steps > 0
                      ? absl::StrCat(settings.loop.max_steps, " steps")
                      : absl::StrCat(settings.loop.max_episodes, " episodes");
  report.eval_episodes = settings.loop.eval_episodes;
  report.final_eval_seed = settings.loop.final_eval_seed;
  report.seeds = sweep.seeds;
  report.first_seed = settings.loop.seed;
  report.combinations = std::move(combinations);
  for (const PlannedRun& run : sweep.runs) {
    auto it = records.find(run.name);
    if (it != records.end() && !it->second.ok) report.failures.push_back(it->second);
  }
  return report;
}

// scripts/plot_sweep.py in the source tree the build came from, or else where `cmake --install`
// puts it beside an installed gymrpc-sweep (<prefix>/share/gymrpc/).
std::string DefaultPlotScript() {
  std::error_code error;
  if (std::filesystem::exists(GYMRPC_PLOT_SWEEP_SCRIPT, error)) return GYMRPC_PLOT_SWEEP_SCRIPT;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return GYMRPC_PLOT_SWEEP_SCRIPT;
  return (self.parent_path().parent_path() / "share" / "gymrpc" / "plot_sweep.py").string();
}

absl::StatusOr<int> Run(int argc, char** argv) {
  const auto start = std::chrono::steady_clock::now();
  ASSIGN_OR_RETURN(const SweepFlags sweep,
                   ParseSweepFlags(argc, argv, GYMRPC_PLOT_PYTHON, DefaultPlotScript()));
  Channels channels;
  for (const std::string& server : sweep.servers) {
    channels.push_back(client::MakeChannel(server, sweep.channel_options));
  }
  ASSIGN_OR_RETURN(const std::optional<Baseline> baseline, CheckBeforeAnyRun(sweep, channels));

  ASSIGN_OR_RETURN(std::unique_ptr<SweepDirectory> directory,
                   SweepDirectory::Open(sweep.out, sweep.settings_lines));
  std::vector<std::string> axis_names;
  for (const GridAxis& axis : sweep.grid.axes()) axis_names.push_back(axis.name);
  ASSIGN_OR_RETURN(std::unique_ptr<RunsCsv> runs_csv,
                   RunsCsv::Open(directory->Path("runs.csv"), axis_names));
  std::map<std::string, RunRecord> records;
  std::vector<const PlannedRun*> pending;
  for (const PlannedRun& run : sweep.runs) {
    auto it = runs_csv->finished().find(run.name);
    if (it != runs_csv->finished().end()) {
      records[run.name] = it->second;
    } else {
      pending.push_back(&run);
    }
  }
  const auto already_finished = static_cast<int64_t>(records.size());
  std::cerr << "gymrpc-sweep: " << sweep.runs.size() << " runs (" << sweep.grid.size()
            << " combinations x " << sweep.seeds << (sweep.seeds == 1 ? " seed); " : " seeds); ")
            << already_finished << " already finished in " << sweep.out;
  if (runs_csv->dropped_failed() > 0) {
    std::cerr << ", " << runs_csv->dropped_failed() << " failed before and run again";
  }
  std::cerr << "; " << pending.size() << " to run on " << sweep.servers.size()
            << (sweep.servers.size() > 1 ? " servers, " : " server, ")
            << std::min<size_t>(static_cast<size_t>(sweep.parallel), pending.size())
            << " at a time\n";
  RETURN_IF_ERROR(RunPending(sweep, channels, *directory, *runs_csv, pending, records));

  std::vector<CombinationFigures> combinations =
      FiguresOfCombinations(sweep.grid, sweep.runs, records);
  RETURN_IF_ERROR(WriteFigures(sweep, *directory, combinations, baseline));
  absl::Status plotted = absl::OkStatus();
  if (sweep.plot && !sweep.grid.axes().empty()) {
    plotted = RunProgram({sweep.python, sweep.plot_script, sweep.out});
  }

  SweepReport report = MakeReport(sweep, std::move(combinations), records);
  std::vector<std::string> words = {"gymrpc-sweep"};
  for (int i = 1; i < argc; ++i) words.push_back(argv[i]);
  report.command = absl::StrJoin(words, " ");
  report.baseline = baseline ? &*baseline : nullptr;
  report.heatmaps = Heatmaps(sweep.out);
  report.ran = static_cast<int64_t>(pending.size());
  report.already_finished = already_finished;
  report.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RETURN_IF_ERROR(
      WriteFileAtomically(directory->Path("summary.md"), SummaryMarkdown(sweep.grid, report)));

  std::cout << "sweep: ran " << report.ran << " runs (" << report.failures.size() << " failed), "
            << already_finished << " had finished before, in "
            << FormatDuration(report.wall_seconds) << "\n"
            << "best: " << BestCombinationLine(sweep.grid, report) << "\n"
            << "wrote " << directory->Path("summary.md") << std::endl;
  if (!plotted.ok()) {
    return absl::Status(plotted.code(),
                        absl::StrCat("drawing the heatmaps failed (", plotted.message(),
                                     "); every other file is written; draw them with "
                                     "scripts/plot_sweep.py ",
                                     sweep.out));
  }
  return report.failures.empty() ? 0 : 3;
}

}  // namespace
}  // namespace gymrpc::sweep

int main(int argc, char** argv) {
  return gymrpc::train::ToolMain(argc, argv, "gymrpc-sweep", gymrpc::sweep::kSweepUsage,
                                 gymrpc::sweep::Run);
}
