// QTable: a table of action values, one row of num_actions values for each of num_states
// states, and its file format.
//
// File format (what Save writes, Load reads): a text header of "key value" lines,
//   gymrpc-q-table 1
//   kind q_learning
//   states 500
//   actions 6
//   <key> <value>      (the caller's metadata: spaces, discretizer settings, ...)
//   data
// then states * actions values as IEEE-754 binary64, little-endian, row by row (state-major),
// and nothing after them. Values are stored bit for bit, so a table loads exactly as saved.
#ifndef GYMRPC_RL_AGENTS_Q_TABLE_H_
#define GYMRPC_RL_AGENTS_Q_TABLE_H_

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/rng.h"

namespace gymrpc::agents {

struct QTableFile;

class QTable {
 public:
  // The largest table (states * actions) an agent may build or load: 2^26 values, 512 MiB.
  static constexpr int64_t kMaxEntries = int64_t{1} << 26;

  // OK when 1 <= num_states, 1 <= num_actions and num_states * num_actions <= kMaxEntries;
  // otherwise InvalidArgument giving the sizes.
  static absl::Status CheckSize(int64_t num_states, int64_t num_actions);

  QTable() = default;
  // Requires CheckSize(num_states, num_actions) to be OK.
  QTable(int64_t num_states, int64_t num_actions, double initial_value = 0.0);

  int64_t num_states() const { return num_states_; }
  int64_t num_actions() const { return num_actions_; }

  double operator()(int64_t state, int64_t action) const { return values_[Index(state, action)]; }
  double& operator()(int64_t state, int64_t action) { return values_[Index(state, action)]; }
  std::span<const double> Row(int64_t state) const {
    return {values_.data() + Index(state, 0), static_cast<size_t>(num_actions_)};
  }
  // The largest value of the state's row.
  double Max(int64_t state) const;
  // The index of the largest value of the row, ties broken uniformly at random (GreedyAction).
  int64_t Greedy(int64_t state, Rng& rng) const;

  // Every value, state-major.
  const std::vector<double>& values() const { return values_; }

  // Writes the file described above; `kind` names the agent ("q_learning") and `metadata`
  // holds more "key value" lines (keys without spaces, values without newlines, neither
  // "kind", "states", "actions" nor "data"), atomically (common/atomic_file.h): a failed save
  // leaves the old file whole. InvalidArgument for metadata that cannot be stored.
  absl::Status Save(const std::string& path, const std::string& kind,
                    const std::map<std::string, std::string>& metadata) const;
  // Reads a file written by Save. Errors name the file and the problem: it cannot be read
  // (NotFound), is not a table file, holds another kind of table than `expected_kind`, has
  // bad or too large sizes, or is truncated or longer than its sizes say (InvalidArgument).
  static absl::StatusOr<QTableFile> Load(const std::string& path, const std::string& expected_kind);

  friend bool operator==(const QTable&, const QTable&) = default;

 private:
  size_t Index(int64_t state, int64_t action) const {
    return static_cast<size_t>(state * num_actions_ + action);
  }

  int64_t num_states_ = 0;
  int64_t num_actions_ = 0;
  std::vector<double> values_;
};

struct QTableFile {
  std::string kind;
  // The header's other lines.
  std::map<std::string, std::string> metadata;
  QTable table;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_Q_TABLE_H_
