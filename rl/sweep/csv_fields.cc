#include "rl/sweep/csv_fields.h"

#include "absl/strings/str_replace.h"

namespace gymrpc::sweep {

std::string JoinCsvFields(const std::vector<std::string>& fields) {
  std::string line;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) line += ',';
    const std::string field =
        absl::StrReplaceAll(fields[i], {{"\r\n", " "}, {"\n", " "}, {"\r", " "}});
    if (field.find_first_of(",\"") == std::string::npos) {
      line += field;
    } else {
      line += '"' + absl::StrReplaceAll(field, {{"\"", "\"\""}}) + '"';
    }
  }
  return line;
}

std::optional<std::vector<std::string>> SplitCsvFields(absl::string_view line) {
  std::vector<std::string> fields(1);
  size_t i = 0;
  while (i < line.size()) {
    const char c = line[i];
    if (c == ',') {
      fields.emplace_back();
      ++i;
    } else if (c == '"' && fields.back().empty()) {
      // A quoted field: up to the quote that is not doubled, then a comma or the end.
      ++i;
      while (true) {
        if (i >= line.size()) return std::nullopt;
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            fields.back() += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        fields.back() += line[i++];
      }
      if (i < line.size() && line[i] != ',') return std::nullopt;
    } else {
      fields.back() += c;
      ++i;
    }
  }
  return fields;
}

}  // namespace gymrpc::sweep
