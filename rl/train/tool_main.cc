#include "rl/train/tool_main.h"

#include <iostream>
#include <string>

namespace gymrpc::train {

int ToolMain(int argc, char** argv, absl::string_view tool, absl::string_view usage,
             const std::function<absl::StatusOr<int>(int, char**)>& run) {
  if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << usage;
    return 0;
  }
  absl::StatusOr<int> exit_code = run(argc, argv);
  if (!exit_code.ok()) {
    std::cerr << tool << ": " << exit_code.status() << " (--help lists the flags)\n";
    return 1;
  }
  return *exit_code;
}

}  // namespace gymrpc::train
