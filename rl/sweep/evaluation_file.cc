#include "rl/sweep/evaluation_file.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/atomic_file.h"

namespace gymrpc::sweep {

absl::Status WriteEvaluationFile(const std::string& path, const train::Evaluation& evaluation,
                                 uint64_t first_seed) {
  std::string text = "episode,seed,return,length\n";
  for (size_t k = 0; k < evaluation.returns.size(); ++k) {
    absl::StrAppend(&text, k, ",", first_seed + k, ",",
                    absl::StrFormat("%.10g", evaluation.returns[k]), ",", evaluation.lengths[k],
                    "\n");
  }
  return WriteFileAtomically(path, text);
}

double MaxReturn(const train::Evaluation& evaluation) {
  return evaluation.returns.empty()
             ? 0.0
             : *std::max_element(evaluation.returns.begin(), evaluation.returns.end());
}

double MinReturn(const train::Evaluation& evaluation) {
  return evaluation.returns.empty()
             ? 0.0
             : *std::min_element(evaluation.returns.begin(), evaluation.returns.end());
}

}  // namespace gymrpc::sweep
