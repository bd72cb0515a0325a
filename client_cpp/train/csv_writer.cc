#include "client_cpp/train/csv_writer.h"

#include <cerrno>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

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
