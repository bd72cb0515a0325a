#include "rl/train/training_bookkeeping.h"

#include <filesystem>
#include <map>
#include <numeric>
#include <optional>
#include <random>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"

namespace gymrpc::train {
namespace {

// The mean return of the last episodes, for the progress line.
constexpr size_t kRecentEpisodes = 100;

std::string Format(double value) { return absl::StrCat(value); }

// The first multiple of `every` after `done` (0 when `every` is 0: no schedule).
int64_t NextMultiple(int64_t done, int64_t every) {
  return every > 0 ? (done / every + 1) * every : 0;
}

}  // namespace

// The directory of the training's files: LoopOptions::out_dir, or a temporary one removed at
// the end.
class TrainingBookkeeping::OutDirectory {
 public:
  explicit OutDirectory(const std::string& out_dir) {
    if (!out_dir.empty()) {
      path_ = out_dir;
      return;
    }
    path_ = std::filesystem::temp_directory_path() /
            absl::StrCat("gymrpc-train-", std::random_device()(), std::random_device()());
    std::filesystem::create_directories(path_);
    temporary_ = true;
  }
  ~OutDirectory() {
    std::error_code ignored;
    if (temporary_) std::filesystem::remove_all(path_, ignored);
  }
  std::string path() const { return path_.string(); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  bool temporary() const { return temporary_; }

 private:
  std::filesystem::path path_;
  bool temporary_ = false;
};

absl::StatusOr<std::unique_ptr<TrainingBookkeeping>> TrainingBookkeeping::Start(
    client::Env& eval_env, agents::Agent& agent, const LoopOptions& options) {
  if (options.max_steps <= 0 && options.max_episodes <= 0) {
    return absl::InvalidArgumentError("give a budget: a number of steps or of episodes");
  }
  if (options.resume && options.out_dir.empty()) {
    return absl::InvalidArgumentError("resuming a run needs its out_dir, where its checkpoint is");
  }
  std::optional<Checkpoint> checkpoint;
  if (options.resume) {
    absl::StatusOr<Checkpoint> read = ReadCheckpoint(options.out_dir);
    if (read.ok()) {
      checkpoint = *std::move(read);
    } else if (read.status().code() != absl::StatusCode::kNotFound) {
      return read.status();
    }
  }
  std::unique_ptr<TrainingBookkeeping> training(new TrainingBookkeeping(
      eval_env, agent, options, std::make_unique<OutDirectory>(options.out_dir)));
  if (checkpoint) RETURN_IF_ERROR(training->ResumeFrom(*checkpoint));
  for (const auto& [name, value] : agent.Metrics()) training->metric_names_.push_back(name);
  if (!training->directory_->temporary()) {
    std::vector<std::string> episode_columns = {"episode", "total_steps", "length",
                                                "return",  "terminated",  "wall_seconds"};
    episode_columns.insert(episode_columns.end(), training->metric_names_.begin(),
                           training->metric_names_.end());
    std::vector<std::string> eval_columns = {"total_steps", "episode",     "mean_return",
                                             "std_return",  "mean_length", "best"};
    const std::string episodes_path = training->directory_->File("episodes.csv");
    const std::string eval_path = training->directory_->File("eval.csv");
    if (checkpoint) {
      ASSIGN_OR_RETURN(training->episodes_csv_,
                       CsvWriter::Continue(episodes_path, episode_columns, checkpoint->episodes));
      ASSIGN_OR_RETURN(training->eval_csv_,
                       CsvWriter::Continue(eval_path, eval_columns, checkpoint->evaluations));
    } else {
      ASSIGN_OR_RETURN(training->episodes_csv_, CsvWriter::Open(episodes_path, episode_columns));
      ASSIGN_OR_RETURN(training->eval_csv_, CsvWriter::Open(eval_path, eval_columns));
    }
    if (options.tensorboard) {
      ASSIGN_OR_RETURN(training->events_,
                       tensorboard::EventWriter::Open(training->directory_->File("tensorboard")));
    }
  }
  return training;
}

TrainingBookkeeping::TrainingBookkeeping(client::Env& eval_env, agents::Agent& agent,
                                         const LoopOptions& options,
                                         std::unique_ptr<OutDirectory> directory)
    : eval_env_(eval_env),
      agent_(agent),
      options_(options),
      directory_(std::move(directory)),
      progress_(options.show_progress),
      start_(std::chrono::steady_clock::now()),
      next_eval_step_(options.eval_every_steps),
      next_checkpoint_step_(options.checkpoint_every_steps) {}

TrainingBookkeeping::~TrainingBookkeeping() = default;

absl::Status TrainingBookkeeping::ResumeFrom(const Checkpoint& checkpoint) {
  if (absl::Status loaded = agent_.Load(directory_->File(checkpoint.policy_file)); !loaded.ok()) {
    return absl::Status(loaded.code(), absl::StrCat("resuming from the checkpoint in ",
                                                    directory_->path(), ": ", loaded.message()));
  }
  result_.steps = checkpoint.steps;
  result_.episodes = checkpoint.episodes;
  result_.stopped_early = checkpoint.stopped_early;
  result_.resumed_from_step = checkpoint.steps;
  has_best_ = checkpoint.best_eval_step >= 0;
  result_.best_eval_mean_return = checkpoint.best_eval_mean_return;
  result_.best_eval_step = checkpoint.best_eval_step;
  evaluations_ = checkpoint.evaluations;
  // Evaluations and checkpoints fall on multiples of their intervals, as in an unbroken run.
  next_eval_step_ = NextMultiple(checkpoint.steps, options_.eval_every_steps);
  next_checkpoint_step_ = NextMultiple(checkpoint.steps, options_.checkpoint_every_steps);
  start_ -= std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(checkpoint.wall_seconds));
  checkpoints_ = checkpoint.number;
  checkpointed_steps_ = checkpoint.steps;
  checkpointed_episodes_ = checkpoint.episodes;
  checkpointed_evaluations_ = checkpoint.evaluations;
  return absl::OkStatus();
}

bool TrainingBookkeeping::BudgetLeft() const {
  return !result_.stopped_early &&
         (options_.max_steps <= 0 || result_.steps < options_.max_steps) &&
         (options_.max_episodes <= 0 || result_.episodes < options_.max_episodes);
}

bool TrainingBookkeeping::MustStopNow() const {
  return result_.stopped_early || (options_.max_steps > 0 && result_.steps >= options_.max_steps);
}

absl::Status TrainingBookkeeping::CountStep() {
  ++result_.steps;
  reconnects_in_a_row_ = 0;
  if (options_.eval_every_steps > 0 && result_.steps >= next_eval_step_) {
    next_eval_step_ += options_.eval_every_steps;
    RETURN_IF_ERROR(EvaluateAndKeepBest());
  }
  if (checkpointing() && result_.steps >= next_checkpoint_step_) {
    next_checkpoint_step_ += options_.checkpoint_every_steps;
    RETURN_IF_ERROR(WriteCheckpoint());
  }
  return absl::OkStatus();
}

absl::Status TrainingBookkeeping::EndEpisode(double episode_return, int64_t length,
                                             bool terminated) {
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
  if (events_) {
    RETURN_IF_ERROR(events_->AddScalar("train/episode_return", result_.steps, episode_return));
    RETURN_IF_ERROR(events_->AddScalar("train/episode_length", result_.steps, length));
    for (const auto& [name, value] : metrics) {
      RETURN_IF_ERROR(events_->AddScalar("train/" + name, result_.steps, value));
    }
  }
  progress_.Update(result_.episodes, result_.steps,
                   std::accumulate(recent_.begin(), recent_.end(), 0.0) / recent_.size(), metrics);
  if (options_.eval_every_episodes > 0 && result_.episodes % options_.eval_every_episodes == 0) {
    RETURN_IF_ERROR(EvaluateAndKeepBest());
  }
  return absl::OkStatus();
}

void TrainingBookkeeping::DropEpisode() { agent_.EndEpisode(); }

absl::Status TrainingBookkeeping::ReconnectAfter(const absl::Status& failure,
                                                 const std::function<absl::Status()>& reconnect) {
  const bool gone = failure.code() == absl::StatusCode::kUnavailable ||
                    failure.code() == absl::StatusCode::kNotFound;
  if (!gone || options_.max_reconnects_in_a_row <= 0) return failure;
  if (reconnects_in_a_row_ >= options_.max_reconnects_in_a_row) {
    return absl::Status(failure.code(),
                        absl::StrCat(failure.message(), " (after ", reconnects_in_a_row_,
                                     " reconnects with no training step between them)"));
  }
  if (options_.on_reconnect) options_.on_reconnect(failure);
  ++reconnects_in_a_row_;
  const absl::Status remade = reconnect();
  if (remade.code() == absl::StatusCode::kUnimplemented) return failure;  // A local environment.
  if (!remade.ok()) {
    return absl::Status(remade.code(),
                        absl::StrCat("an environment was lost (", failure.message(),
                                     ") and could not be made again: ", remade.message()));
  }
  ++result_.reconnects;
  return absl::OkStatus();
}

absl::StatusOr<Evaluation> TrainingBookkeeping::EvaluateWithReconnects(uint64_t first_seed) {
  while (true) {
    absl::StatusOr<Evaluation> evaluation =
        Evaluate(eval_env_, agent_, options_.eval_episodes, first_seed);
    if (evaluation.ok()) return evaluation;
    RETURN_IF_ERROR(ReconnectAfter(evaluation.status(), [this] { return eval_env_.Reconnect(); }));
  }
}

absl::Status TrainingBookkeeping::EvaluateAndKeepBest() {
  ASSIGN_OR_RETURN(Evaluation evaluation, EvaluateWithReconnects(options_.eval_seed));
  const bool best = !has_best_ || evaluation.mean_return > result_.best_eval_mean_return;
  if (best) {
    has_best_ = true;
    result_.best_eval_mean_return = evaluation.mean_return;
    result_.best_eval_step = result_.steps;
    RETURN_IF_ERROR(agent_.Save(directory_->File("best_policy")));
  }
  progress_.ShowEvaluations(evaluation.mean_return, result_.best_eval_mean_return);
  if (options_.stop_at_eval_return && evaluation.mean_return >= *options_.stop_at_eval_return) {
    result_.stopped_early = true;
  }
  if (eval_csv_) {
    RETURN_IF_ERROR(eval_csv_->Write({absl::StrCat(result_.steps), absl::StrCat(result_.episodes),
                                      Format(evaluation.mean_return), Format(evaluation.std_return),
                                      Format(evaluation.mean_length), best ? "1" : "0"}));
  }
  if (events_) {
    RETURN_IF_ERROR(events_->AddScalar("eval/mean_return", result_.steps, evaluation.mean_return));
    RETURN_IF_ERROR(events_->AddScalar("eval/std_return", result_.steps, evaluation.std_return));
    RETURN_IF_ERROR(events_->AddScalar("eval/mean_length", result_.steps, evaluation.mean_length));
  }
  ++evaluations_;
  // The best policy just saved and the checkpoint then agree on what was best.
  if (checkpointing()) RETURN_IF_ERROR(WriteCheckpoint());
  return absl::OkStatus();
}

bool TrainingBookkeeping::checkpointing() const {
  return !directory_->temporary() && options_.checkpoint_every_steps > 0;
}

absl::Status TrainingBookkeeping::WriteCheckpoint() {
  if (result_.steps == checkpointed_steps_ && result_.episodes == checkpointed_episodes_ &&
      evaluations_ == checkpointed_evaluations_) {
    return absl::OkStatus();
  }
  Checkpoint checkpoint;
  checkpoint.steps = result_.steps;
  checkpoint.episodes = result_.episodes;
  checkpoint.evaluations = evaluations_;
  checkpoint.best_eval_mean_return = result_.best_eval_mean_return;
  checkpoint.best_eval_step = has_best_ ? result_.best_eval_step : -1;
  checkpoint.stopped_early = result_.stopped_early;
  checkpoint.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  checkpoint.number = checkpoints_ + 1;
  RETURN_IF_ERROR(SaveCheckpoint(directory_->path(), agent_, checkpoint));
  checkpoints_ = checkpoint.number;
  checkpointed_steps_ = result_.steps;
  checkpointed_episodes_ = result_.episodes;
  checkpointed_evaluations_ = evaluations_;
  return absl::OkStatus();
}

absl::StatusOr<TrainingResult> TrainingBookkeeping::Finish() {
  RETURN_IF_ERROR(agent_.Save(directory_->File("policy")));
  if (checkpointing()) RETURN_IF_ERROR(WriteCheckpoint());
  // The kept policy is the best evaluated one; without periodic evaluations, the last one.
  if (has_best_) RETURN_IF_ERROR(agent_.Load(directory_->File("best_policy")));
  ASSIGN_OR_RETURN(result_.final_evaluation, EvaluateWithReconnects(options_.final_eval_seed));
  return result_;
}

}  // namespace gymrpc::train
