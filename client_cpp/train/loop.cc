#include "client_cpp/train/loop.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <random>

#include "absl/strings/str_cat.h"
#include "client_cpp/train/csv_writer.h"
#include "client_cpp/train/progress_line.h"
#include "common/status_macros.h"

namespace gymrpc::train {
namespace {

// The mean return of the last episodes, for the progress line.
constexpr size_t kRecentEpisodes = 100;

// A directory for the run's files: the user's, or a temporary one removed at the end.
class RunDirectory {
 public:
  explicit RunDirectory(const std::string& out_dir) {
    if (!out_dir.empty()) {
      path_ = out_dir;
      return;
    }
    path_ = std::filesystem::temp_directory_path() /
            absl::StrCat("gymrpc-train-", std::random_device()(), std::random_device()());
    std::filesystem::create_directories(path_);
    temporary_ = true;
  }
  ~RunDirectory() {
    std::error_code ignored;
    if (temporary_) std::filesystem::remove_all(path_, ignored);
  }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  bool temporary() const { return temporary_; }

 private:
  std::filesystem::path path_;
  bool temporary_ = false;
};

std::string Format(double value) { return absl::StrCat(value); }

}  // namespace

absl::StatusOr<Evaluation> Evaluate(client::Env& env, agents::Agent& agent, int episodes,
                                    uint64_t first_seed, const EvaluationStepCallback& on_step) {
  Evaluation evaluation;
  for (int k = 0; k < episodes; ++k) {
    ASSIGN_OR_RETURN(ResetResult reset, env.Reset(first_seed + k, {}));
    Tensor observation = std::move(reset.observation);
    double episode_return = 0.0;
    int64_t length = 0;
    for (bool done = false; !done;) {
      ASSIGN_OR_RETURN(StepResult step, env.Step(agent.Act(observation, /*explore=*/false)));
      if (on_step) on_step(k, step);
      episode_return += step.reward;
      ++length;
      done = step.terminated || step.truncated;
      observation = std::move(step.observation);
    }
    evaluation.returns.push_back(episode_return);
    evaluation.lengths.push_back(length);
  }
  if (episodes > 0) {
    const double n = episodes;
    evaluation.mean_return =
        std::accumulate(evaluation.returns.begin(), evaluation.returns.end(), 0.0) / n;
    double squares = 0.0;
    for (double r : evaluation.returns)
      squares += (r - evaluation.mean_return) * (r - evaluation.mean_return);
    evaluation.std_return = std::sqrt(squares / n);
    evaluation.mean_length =
        std::accumulate(evaluation.lengths.begin(), evaluation.lengths.end(), 0.0) / n;
  }
  return evaluation;
}

absl::StatusOr<TrainingResult> Train(client::Env& env, client::Env& eval_env, agents::Agent& agent,
                                     const LoopOptions& options) {
  if (options.max_steps <= 0 && options.max_episodes <= 0) {
    return absl::InvalidArgumentError("give a budget: a number of steps or of episodes");
  }
  const RunDirectory directory(options.out_dir);
  const bool write_logs = !directory.temporary();
  std::unique_ptr<CsvWriter> episodes_csv;
  std::unique_ptr<CsvWriter> eval_csv;
  std::vector<std::string> metric_names;
  for (const auto& [name, value] : agent.Metrics()) metric_names.push_back(name);
  if (write_logs) {
    std::vector<std::string> columns = {"episode", "total_steps", "length",
                                        "return",  "terminated",  "wall_seconds"};
    columns.insert(columns.end(), metric_names.begin(), metric_names.end());
    ASSIGN_OR_RETURN(episodes_csv, CsvWriter::Open(directory.File("episodes.csv"), columns));
    ASSIGN_OR_RETURN(eval_csv, CsvWriter::Open(directory.File("eval.csv"),
                                               {"total_steps", "episode", "mean_return",
                                                "std_return", "mean_length", "best"}));
  }

  TrainingResult result;
  ProgressLine progress(options.show_progress);
  std::deque<double> recent;
  const auto start = std::chrono::steady_clock::now();
  bool has_best = false;
  int64_t next_eval_step = options.eval_every_steps;

  auto evaluate_and_keep_best = [&]() -> absl::Status {
    ASSIGN_OR_RETURN(Evaluation evaluation,
                     Evaluate(eval_env, agent, options.eval_episodes, options.eval_seed));
    const bool best = !has_best || evaluation.mean_return > result.best_eval_mean_return;
    if (best) {
      has_best = true;
      result.best_eval_mean_return = evaluation.mean_return;
      result.best_eval_step = result.steps;
      RETURN_IF_ERROR(agent.Save(directory.File("best_policy")));
    }
    if (options.stop_at_eval_return && evaluation.mean_return >= *options.stop_at_eval_return) {
      result.stopped_early = true;
    }
    if (eval_csv) {
      RETURN_IF_ERROR(
          eval_csv->Write({absl::StrCat(result.steps), absl::StrCat(result.episodes),
                           Format(evaluation.mean_return), Format(evaluation.std_return),
                           Format(evaluation.mean_length), best ? "1" : "0"}));
    }
    return absl::OkStatus();
  };

  std::optional<uint64_t> seed = options.seed;
  auto budget_left = [&] {
    return !result.stopped_early && (options.max_steps <= 0 || result.steps < options.max_steps) &&
           (options.max_episodes <= 0 || result.episodes < options.max_episodes);
  };
  while (budget_left()) {
    ASSIGN_OR_RETURN(ResetResult reset, env.Reset(seed, {}));
    seed.reset();
    Tensor observation = std::move(reset.observation);
    double episode_return = 0.0;
    int64_t length = 0;
    bool terminated = false;
    for (bool done = false; !done;) {
      Tensor action = agent.Act(observation, /*explore=*/true);
      ASSIGN_OR_RETURN(StepResult step, env.Step(action));
      episode_return += step.reward;
      ++length;
      ++result.steps;
      terminated = step.terminated;
      done = step.terminated || step.truncated;
      agent.Observe({std::move(observation), std::move(action), step.reward, step.observation,
                     step.terminated, step.truncated});
      observation = std::move(step.observation);
      // A step budget may end the run mid-episode; the episode is logged as cut short.
      if (options.max_steps > 0 && result.steps >= options.max_steps) done = true;
      if (options.eval_every_steps > 0 && result.steps >= next_eval_step) {
        next_eval_step += options.eval_every_steps;
        RETURN_IF_ERROR(evaluate_and_keep_best());
        if (result.stopped_early) done = true;
      }
    }
    agent.EndEpisode();
    ++result.episodes;
    result.episode_returns.push_back(episode_return);
    recent.push_back(episode_return);
    if (recent.size() > kRecentEpisodes) recent.pop_front();
    const std::map<std::string, double> metrics = agent.Metrics();
    if (episodes_csv) {
      std::vector<std::string> row = {
          absl::StrCat(result.episodes),
          absl::StrCat(result.steps),
          absl::StrCat(length),
          Format(episode_return),
          terminated ? "1" : "0",
          Format(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count())};
      for (const std::string& name : metric_names) {
        auto it = metrics.find(name);
        row.push_back(it == metrics.end() ? "" : Format(it->second));
      }
      RETURN_IF_ERROR(episodes_csv->Write(row));
    }
    progress.Update(result.episodes, result.steps,
                    std::accumulate(recent.begin(), recent.end(), 0.0) / recent.size(), metrics);
    if (options.eval_every_episodes > 0 && result.episodes % options.eval_every_episodes == 0) {
      RETURN_IF_ERROR(evaluate_and_keep_best());
    }
  }
  RETURN_IF_ERROR(agent.Save(directory.File("policy")));
  // The kept policy is the best evaluated one; without periodic evaluations, the last one.
  if (has_best) RETURN_IF_ERROR(agent.Load(directory.File("best_policy")));
  ASSIGN_OR_RETURN(result.final_evaluation,
                   Evaluate(eval_env, agent, options.eval_episodes, options.final_eval_seed));
  return result;
}

}  // namespace gymrpc::train
