// CsvWriter: one CSV file with a fixed header, flushed after every row, so a run's log can be
// read (and plotted) while it trains and survives a crash.
#ifndef GYMRPC_RL_TRAIN_CSV_WRITER_H_
#define GYMRPC_RL_TRAIN_CSV_WRITER_H_

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace gymrpc::train {

class CsvWriter {
 public:
  // Creates (or truncates) `path` and writes the header row.
  static absl::StatusOr<std::unique_ptr<CsvWriter>> Open(const std::string& path,
                                                         std::vector<std::string> columns);
  // Goes on with a file that Open wrote: keeps its header and first `rows` rows (rows written
  // after a checkpoint are dropped, atomically) and appends after them. NotFound without the
  // file; FailedPrecondition when its header is not `columns`; DataLoss when it has fewer rows.
  static absl::StatusOr<std::unique_ptr<CsvWriter>> Continue(const std::string& path,
                                                             std::vector<std::string> columns,
                                                             int64_t rows);

  // Writes one row; `values` must have one entry per column.
  absl::Status Write(const std::vector<std::string>& values);

  const std::vector<std::string>& columns() const { return columns_; }

 private:
  CsvWriter(std::string path, std::vector<std::string> columns)
      : path_(std::move(path)), columns_(std::move(columns)) {}

  std::string path_;
  std::vector<std::string> columns_;
  std::ofstream out_;
};

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_CSV_WRITER_H_
