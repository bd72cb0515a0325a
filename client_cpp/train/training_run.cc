#include "client_cpp/train/training_run.h"

#include <filesystem>
#include <map>
#include <numeric>
#include <random>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"

namespace gymrpc::train {
namespace {

// The mean return of the last episodes, for the progress line.
constexpr size_t kRecentEpisodes = 100;

std::string Format(double value) { return absl::StrCat(value); }

}  // namespace

// A directory for the run's files: the user's, or a temporary one removed at the end.
class TrainingRun::RunDirectory {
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

absl::StatusOr<std::unique_ptr<TrainingRun>> TrainingRun::Start(client::Env& eval_env,
                                                                agents::Agent& agent,
                                                                const LoopOptions& options) {
  if (options.max_steps <= 0 && options.max_episodes <= 0) {
    return absl::InvalidArgumentError("give a budget: a number of steps or of episodes");
  }
  std::unique_ptr<TrainingRun> run(
      new TrainingRun(eval_env, agent, options, std::make_unique<RunDirectory>(options.out_dir)));
  for (const auto& [name, value] : agent.Metrics()) run->metric_names_.push_back(name);
  if (!run->directory_->temporary()) {
    std::vector<std::string> columns = {"episode", "total_steps", "length",
                                        "return",  "terminated",  "wall_seconds"};
    columns.insert(columns.end(), run->metric_names_.begin(), run->metric_names_.end());
    ASSIGN_OR_RETURN(run->episodes_csv_,
                     CsvWriter::Open(run->directory_->File("episodes.csv"), columns));
    ASSIGN_OR_RETURN(run->eval_csv_, CsvWriter::Open(run->directory_->File("eval.csv"),
                                                     {"total_steps", "episode", "mean_return",
                                                      "std_return", "mean_length", "best"}));
  }
  return run;
}

TrainingRun::TrainingRun(client::Env& eval_env, agents::Agent& agent, const LoopOptions& options,
                         std::unique_ptr<RunDirectory> directory)
    : eval_env_(eval_env),
      agent_(agent),
      options_(options),
      directory_(std::move(directory)),
      progress_(options.show_progress),
      start_(std::chrono::steady_clock::now()),
      next_eval_step_(options.eval_every_steps) {}

TrainingRun::~TrainingRun() = default;

bool TrainingRun::BudgetLeft() const {
  return !result_.stopped_early &&
         (options_.max_steps <= 0 || result_.steps < options_.max_steps) &&
         (options_.max_episodes <= 0 || result_.episodes < options_.max_episodes);
}

bool TrainingRun::MustStopNow() const {
  return result_.stopped_early || (options_.max_steps > 0 && result_.steps >= options_.max_steps);
}

absl::Status TrainingRun::CountStep() {
  ++result_.steps;
  if (options_.eval_every_steps > 0 && result_.steps >= next_eval_step_) {
    next_eval_step_ += options_.eval_every_steps;
    RETURN_IF_ERROR(EvaluateAndKeepBest());
  }
  return absl::OkStatus();
}

absl::Status TrainingRun::EndEpisode(double episode_return, int64_t length, bool terminated) {
  agent_.EndEpisode();
  ++result_.episodes;
  result_.episode_returns.push_back(episode_return);
  recent_.push_back(episode_return);
  if (recent_.size() > kRecentEpisodes) recent_.pop_front();
  const std::map<std::string, double> metrics = agent_.Metrics();
  if (episodes_csv_) {
    std::vector<std::string> row = {
        absl::StrCat(result_.episodes),
        absl::StrCat(result_.steps),
        absl::StrCat(length),
        Format(episode_return),
        terminated ? "1" : "0",
        Format(std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count())};
    for (const std::string& name : metric_names_) {
      auto it = metrics.find(name);
      row.push_back(it == metrics.end() ? "" : Format(it->second));
    }
    RETURN_IF_ERROR(episodes_csv_->Write(row));
  }
  progress_.Update(result_.episodes, result_.steps,
                   std::accumulate(recent_.begin(), recent_.end(), 0.0) / recent_.size(), metrics);
  if (options_.eval_every_episodes > 0 && result_.episodes % options_.eval_every_episodes == 0) {
    RETURN_IF_ERROR(EvaluateAndKeepBest());
  }
  return absl::OkStatus();
}

absl::Status TrainingRun::EvaluateAndKeepBest() {
  ASSIGN_OR_RETURN(Evaluation evaluation,
                   Evaluate(eval_env_, agent_, options_.eval_episodes, options_.eval_seed));
  const bool best = !has_best_ || evaluation.mean_return > result_.best_eval_mean_return;
  if (best) {
    has_best_ = true;
    result_.best_eval_mean_return = evaluation.mean_return;
    result_.best_eval_step = result_.steps;
    RETURN_IF_ERROR(agent_.Save(directory_->File("best_policy")));
  }
  if (options_.stop_at_eval_return && evaluation.mean_return >= *options_.stop_at_eval_return) {
    result_.stopped_early = true;
  }
  if (eval_csv_) {
    RETURN_IF_ERROR(eval_csv_->Write({absl::StrCat(result_.steps), absl::StrCat(result_.episodes),
                                      Format(evaluation.mean_return), Format(evaluation.std_return),
                                      Format(evaluation.mean_length), best ? "1" : "0"}));
  }
  return absl::OkStatus();
}

absl::StatusOr<TrainingResult> TrainingRun::Finish() {
  RETURN_IF_ERROR(agent_.Save(directory_->File("policy")));
  // The kept policy is the best evaluated one; without periodic evaluations, the last one.
  if (has_best_) RETURN_IF_ERROR(agent_.Load(directory_->File("best_policy")));
  ASSIGN_OR_RETURN(result_.final_evaluation,
                   Evaluate(eval_env_, agent_, options_.eval_episodes, options_.final_eval_seed));
  return result_;
}

}  // namespace gymrpc::train
