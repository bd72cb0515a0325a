// Reading what a training run wrote, for the tests that check its logs: a whole file, the rows
// of a CSV file, a field of a row.
#ifndef GYMRPC_TESTS_LOG_FILES_H_
#define GYMRPC_TESTS_LOG_FILES_H_

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"

namespace gymrpc::testing {

// The whole of `path`; empty if it cannot be read.
inline std::string ReadFile(const std::string& path) {
  std::stringstream contents;
  contents << std::ifstream(path).rdbuf();
  return contents.str();
}

// The rows of a CSV file, its header left out.
inline std::vector<std::string> DataRows(const std::string& path) {
  std::vector<std::string> lines = absl::StrSplit(ReadFile(path), '\n', absl::SkipEmpty());
  if (!lines.empty()) lines.erase(lines.begin());
  return lines;
}

// Field `column` of a CSV row; empty past its end.
inline std::string CsvField(const std::string& row, int column) {
  std::vector<std::string> fields = absl::StrSplit(row, ',');
  return column < static_cast<int>(fields.size()) ? fields[column] : "";
}

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_LOG_FILES_H_
