#include "rl/train/csv_writer.h"

#include <cerrno>
#include <cstring>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/atomic_file.h"
#include "common/status_macros.h"
#include "common/text_file.h"

namespace gymrpc::train {

absl::StatusOr<std::unique_ptr<CsvWriter>> CsvWriter::Open(const std::string& path,
                                                           std::vector<std::string> columns) {
  std::unique_ptr<CsvWriter> writer(new CsvWriter(path, std::move(columns)));
  writer->out_.open(path, std::ios::out | std::ios::trunc);
  if (!writer->out_) {
    return absl::UnavailableError(
        absl::StrCat("cannot write '", path, "': ", std::strerror(errno)));
  }
  if (absl::Status s = writer->Write(writer->columns_); !s.ok()) return s;
  return writer;
}

absl::StatusOr<std::unique_ptr<CsvWriter>> CsvWriter::Continue(const std::string& path,
                                                               std::vector<std::string> columns,
                                                               int64_t rows) {
  absl::StatusOr<std::string> text = ReadWholeFile(path);
  if (!text.ok()) return absl::NotFoundError(absl::StrCat("cannot read '", path, "' to go on"));
  const std::string header = absl::StrCat(absl::StrJoin(columns, ","), "\n");
  if (!absl::StartsWith(*text, header)) {
    return absl::FailedPreconditionError(absl::StrCat(
        path, " does not start with the header of this run's log: ", absl::StrJoin(columns, ",")));
  }
  // The header and `rows` whole lines.
  size_t end = header.size();
  for (int64_t row = 0; row < rows; ++row) {
    const size_t newline = text->find('\n', end);
    if (newline == std::string::npos) {
      return absl::DataLossError(
          absl::StrCat(path, " has ", row, " rows, fewer than the checkpoint's ", rows));
    }
    end = newline + 1;
  }
  text->resize(end);
  RETURN_IF_ERROR(WriteFileAtomically(path, *text));
  std::unique_ptr<CsvWriter> writer(new CsvWriter(path, std::move(columns)));
  writer->out_.open(path, std::ios::out | std::ios::app);
  if (!writer->out_) {
    return absl::UnavailableError(
        absl::StrCat("cannot append to '", path, "': ", std::strerror(errno)));
  }
  return writer;
}

absl::Status CsvWriter::Write(const std::vector<std::string>& values) {
  if (values.size() != columns_.size()) {
    return absl::InternalError(absl::StrCat(path_, ": a row of ", values.size(), " values for ",
                                            columns_.size(), " columns"));
  }
  out_ << absl::StrJoin(values, ",") << '\n';
  out_.flush();
  if (!out_) return absl::UnavailableError(absl::StrCat("writing '", path_, "' failed"));
  return absl::OkStatus();
}

}  // namespace gymrpc::train
