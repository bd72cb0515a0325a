// One CSV record on one line, as RFC 4180 and Python's csv module write and read it: a field
// with a comma or a quote is quoted, its quotes doubled. Line breaks inside a field become
// spaces, so that every record is one line and a file cut mid-line loses only that record.
#ifndef GYMRPC_RL_SWEEP_CSV_FIELDS_H_
#define GYMRPC_RL_SWEEP_CSV_FIELDS_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace gymrpc::sweep {

std::string JoinCsvFields(const std::vector<std::string>& fields);

// The fields of one line that JoinCsvFields wrote; nullopt for a malformed line (an unclosed
// quote, text after a closing quote).
std::optional<std::vector<std::string>> SplitCsvFields(absl::string_view line);

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_CSV_FIELDS_H_
