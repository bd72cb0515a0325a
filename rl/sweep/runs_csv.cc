#include "rl/sweep/runs_csv.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "common/atomic_file.h"
#include "common/status_macros.h"
#include "common/text_file.h"
#include "rl/sweep/csv_fields.h"

namespace gymrpc::sweep {
namespace {

// The columns after the swept hyperparameters' and the seed.
const std::vector<std::string>& TrailingColumns() {
  static const auto* columns = new std::vector<std::string>{"status",
                                                            "eval_mean_return",
                                                            "eval_max_return",
                                                            "eval_min_return",
                                                            "eval_std_return",
                                                            "eval_mean_length",
                                                            "best_eval_mean_return",
                                                            "best_eval_step",
                                                            "episodes",
                                                            "steps",
                                                            "reconnects",
                                                            "wall_seconds",
                                                            "server",
                                                            "finished_at",
                                                            "message"};
  return *columns;
}

std::string Number(double value) { return absl::StrFormat("%.10g", value); }

std::vector<std::string> Fields(const RunRecord& record) {
  std::vector<std::string> fields = {record.run};
  fields.insert(fields.end(), record.values.begin(), record.values.end());
  fields.push_back(absl::StrCat(record.seed));
  fields.push_back(record.ok ? "ok" : "failed");
  if (record.ok) {
    fields.insert(fields.end(),
                  {Number(record.eval_mean_return), Number(record.eval_max_return),
                   Number(record.eval_min_return), Number(record.eval_std_return),
                   Number(record.eval_mean_length),
                   record.best_eval_mean_return ? Number(*record.best_eval_mean_return) : "",
                   record.best_eval_step >= 0 ? absl::StrCat(record.best_eval_step) : "",
                   absl::StrCat(record.episodes), absl::StrCat(record.steps),
                   absl::StrCat(record.reconnects)});
  } else {
    fields.resize(fields.size() + 10);
  }
  fields.insert(fields.end(),
                {Number(record.wall_seconds), record.server, record.finished_at, record.message});
  return fields;
}

// A finished run's record from its row; nullopt for a row that is not one.
std::optional<RunRecord> FinishedRun(const std::vector<std::string>& fields, size_t num_axes) {
  if (fields.size() != 2 + num_axes + TrailingColumns().size()) return std::nullopt;
  RunRecord record;
  record.run = fields[0];
  record.values.assign(fields.begin() + 1, fields.begin() + 1 + static_cast<ptrdiff_t>(num_axes));
  const std::string* field = &fields[1 + num_axes];
  const auto next = [&field]() -> const std::string& { return *field++; };
  bool parsed = absl::SimpleAtoi(next(), &record.seed);
  record.ok = next() == "ok";
  for (double* value : {&record.eval_mean_return, &record.eval_max_return, &record.eval_min_return,
                        &record.eval_std_return, &record.eval_mean_length}) {
    parsed = absl::SimpleAtod(next(), value) && parsed;
  }
  if (const std::string& best = next(); !best.empty()) {
    double value = 0.0;
    parsed = absl::SimpleAtod(best, &value) && parsed;
    record.best_eval_mean_return = value;
  }
  if (const std::string& step = next(); !step.empty()) {
    parsed = absl::SimpleAtoi(step, &record.best_eval_step) && parsed;
  }
  for (int64_t* value : {&record.episodes, &record.steps, &record.reconnects}) {
    parsed = absl::SimpleAtoi(next(), value) && parsed;
  }
  parsed = absl::SimpleAtod(next(), &record.wall_seconds) && parsed;
  record.server = next();
  record.finished_at = next();
  record.message = next();
  if (!record.ok || !parsed) return std::nullopt;
  return record;
}

}  // namespace

std::vector<std::string> RunsCsv::Columns(const std::vector<std::string>& axis_names) {
  std::vector<std::string> columns = {"run"};
  columns.insert(columns.end(), axis_names.begin(), axis_names.end());
  columns.push_back("seed");
  columns.insert(columns.end(), TrailingColumns().begin(), TrailingColumns().end());
  return columns;
}

absl::StatusOr<std::unique_ptr<RunsCsv>> RunsCsv::Open(const std::string& path,
                                                       const std::vector<std::string>& axis_names) {
  std::unique_ptr<RunsCsv> file(new RunsCsv(path, axis_names.size()));
  const std::string header = JoinCsvFields(Columns(axis_names));
  std::string kept = header + "\n";
  if (absl::StatusOr<std::string> text = ReadWholeFile(path); text.ok()) {
    std::vector<absl::string_view> lines = absl::StrSplit(*text, '\n');
    // What follows the last newline is a line a killed sweep did not finish (or nothing).
    const absl::string_view cut = lines.back();
    lines.pop_back();
    if (!cut.empty()) ++file->dropped_broken_;
    if (lines.empty() || lines[0] != header) {
      if (!lines.empty() || !cut.empty()) {
        return absl::FailedPreconditionError(
            absl::StrCat(path, " holds another sweep's runs (its header is not ", header,
                         "); give another --out, or the --grid flags of that sweep"));
      }
    }
    for (size_t i = 1; i < lines.size(); ++i) {
      const std::optional<std::vector<std::string>> fields = SplitCsvFields(lines[i]);
      const std::optional<RunRecord> record =
          fields ? FinishedRun(*fields, axis_names.size()) : std::nullopt;
      if (record) {
        absl::StrAppend(&kept, lines[i], "\n");
        file->finished_[record->run] = *record;
      } else if (fields && fields->size() > 1 + axis_names.size() + 1 &&
                 (*fields)[2 + axis_names.size()] == "failed") {
        ++file->dropped_failed_;
      } else {
        ++file->dropped_broken_;
      }
    }
  }
  RETURN_IF_ERROR(WriteFileAtomically(path, kept));
  file->out_.open(path, std::ios::out | std::ios::app);
  if (!file->out_) {
    return absl::UnavailableError(
        absl::StrCat("cannot append to '", path, "': ", std::strerror(errno)));
  }
  return file;
}

absl::Status RunsCsv::Append(const RunRecord& record) {
  const std::string line = JoinCsvFields(Fields(record)) + "\n";
  std::lock_guard<std::mutex> lock(mu_);
  out_ << line;
  out_.flush();
  if (!out_) return absl::UnavailableError(absl::StrCat("writing '", path_, "' failed"));
  return absl::OkStatus();
}

std::string UtcTimestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

}  // namespace gymrpc::sweep
