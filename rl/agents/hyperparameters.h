// Hyperparameters: an agent's settings by name, as `gymrpc-train --learning_rate=0.1` gives
// them. Each agent reads the names of its config fields with defaults; Finish() then reports
// the first value that did not parse or was out of range, and any name no field read, so a
// typo ("--learnig_rate") is an error instead of a silently ignored flag.
//
//   Hyperparameters h(values);
//   config.learning_rate = h.Double("learning_rate", 0.1, /*min=*/0.0);
//   config.hidden = h.IntList("hidden", {64, 64});
//   RETURN_IF_ERROR(h.Finish());
#ifndef GYMRPC_RL_AGENTS_HYPERPARAMETERS_H_
#define GYMRPC_RL_AGENTS_HYPERPARAMETERS_H_

#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "absl/status/status.h"

namespace gymrpc::agents {

class Hyperparameters {
 public:
  Hyperparameters() = default;
  explicit Hyperparameters(std::map<std::string, std::string> values)
      : values_(std::move(values)) {}

  // The value of `name`, or `fallback` when it is not given. Bounds are inclusive.
  double Double(const std::string& name, double fallback,
                double min = -std::numeric_limits<double>::infinity(),
                double max = std::numeric_limits<double>::infinity());
  int64_t Int(const std::string& name, int64_t fallback,
              int64_t min = std::numeric_limits<int64_t>::min(),
              int64_t max = std::numeric_limits<int64_t>::max());
  bool Bool(const std::string& name, bool fallback);
  // One of `choices`.
  std::string Choice(const std::string& name, const std::string& fallback,
                     const std::vector<std::string>& choices);
  // Comma-separated whole numbers >= min ("64,64"); "" is the empty list.
  std::vector<int64_t> IntList(const std::string& name, std::vector<int64_t> fallback,
                               int64_t min = 1);

  // A number in [min, max] or one of `keywords` ("auto"), as text: a keyword as given, a number
  // as it was given.
  std::string NumberOrKeyword(const std::string& name, const std::string& fallback,
                              const std::vector<std::string>& keywords,
                              double min = -std::numeric_limits<double>::infinity(),
                              double max = std::numeric_limits<double>::infinity());

  // Comma-separated finite numbers ("-1.5,2"); "" is the empty list.
  std::vector<double> DoubleList(const std::string& name, std::vector<double> fallback);

  // OK when every value parsed and every given name was read; otherwise InvalidArgument naming
  // the first problem (and, for an unknown name, every name that was read).
  absl::Status Finish() const;

  // Every name read so far with the value used, for logs ("learning_rate=0.1").
  const std::map<std::string, std::string>& used() const { return used_; }

 private:
  // The given text for `name` (nullptr when not given); marks the name as read.
  const std::string* Lookup(const std::string& name);
  void Fail(const std::string& name, const std::string& text, const std::string& expected);

  std::map<std::string, std::string> values_;
  std::map<std::string, std::string> used_;
  std::set<std::string> read_;
  absl::Status first_error_;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_HYPERPARAMETERS_H_
