// ToolMain: the main() of the command-line tools (gymrpc-train, gymrpc-sweep, gymrpc-episode):
// --help (or -h) alone prints the usage; otherwise `run` runs, and an error is printed as
// "TOOL: STATUS" with a pointer to --help, exit status 1.
#ifndef GYMRPC_RL_TRAIN_TOOL_MAIN_H_
#define GYMRPC_RL_TRAIN_TOOL_MAIN_H_

#include <functional>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace gymrpc::train {

// `run` returns the exit status of a run that did not fail outright (gymrpc-sweep's 3 for a
// sweep with failed runs).
int ToolMain(int argc, char** argv, absl::string_view tool, absl::string_view usage,
             const std::function<absl::StatusOr<int>(int, char**)>& run);

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_TOOL_MAIN_H_
