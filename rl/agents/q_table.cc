#include "rl/agents/q_table.h"

#include <algorithm>
#include <bit>
#include <fstream>
#include <iterator>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/atomic_file.h"
#include "rl/agents/exploration.h"

namespace gymrpc::agents {
namespace {

constexpr char kMagic[] = "gymrpc-q-table 1";
constexpr char kDataLine[] = "data";
// A header longer than this is not one of ours (and keeps a binary file from being read as
// one huge line).
constexpr size_t kMaxHeaderLine = 1 << 16;
constexpr int kMaxHeaderLines = 1024;

bool IsReservedKey(const std::string& key) {
  return key == "kind" || key == "states" || key == "actions" || key == kDataLine;
}

void AppendLittleEndian(double value, std::string& out) {
  const auto bits = std::bit_cast<uint64_t>(value);
  for (int byte = 0; byte < 8; ++byte)
    out.push_back(static_cast<char>((bits >> (8 * byte)) & 0xff));
}

double ReadLittleEndian(const char* bytes) {
  uint64_t bits = 0;
  for (int byte = 0; byte < 8; ++byte) {
    bits |= static_cast<uint64_t>(static_cast<unsigned char>(bytes[byte])) << (8 * byte);
  }
  return std::bit_cast<double>(bits);
}

absl::Status Invalid(const std::string& path, const std::string& problem) {
  return absl::InvalidArgumentError(absl::StrCat("Q-table file ", path, ": ", problem));
}

}  // namespace

absl::Status QTable::CheckSize(int64_t num_states, int64_t num_actions) {
  if (num_states < 1 || num_actions < 1 || num_states > kMaxEntries / num_actions) {
    return absl::InvalidArgumentError(
        absl::StrCat("a table of ", num_states, " states x ", num_actions,
                     " actions is not allowed: expected at least 1 of each and at most ",
                     kMaxEntries, " values in all"));
  }
  return absl::OkStatus();
}

QTable::QTable(int64_t num_states, int64_t num_actions, double initial_value)
    : num_states_(num_states),
      num_actions_(num_actions),
      values_(static_cast<size_t>(num_states * num_actions), initial_value) {}

double QTable::Max(int64_t state) const {
  const std::span<const double> row = Row(state);
  return *std::max_element(row.begin(), row.end());
}

int64_t QTable::Greedy(int64_t state, Rng& rng) const { return GreedyAction(Row(state), rng); }

absl::Status QTable::Save(const std::string& path, const std::string& kind,
                          const std::map<std::string, std::string>& metadata) const {
  std::string out = absl::StrCat(kMagic, "\nkind ", kind, "\nstates ", num_states_, "\nactions ",
                                 num_actions_, "\n");
  for (const auto& [key, value] : metadata) {
    if (key.empty() || key.find_first_of(" \n") != std::string::npos || IsReservedKey(key) ||
        value.find('\n') != std::string::npos) {
      return absl::InvalidArgumentError(
          absl::StrCat("Q-table metadata key '", key, "' or its value cannot be stored"));
    }
    absl::StrAppend(&out, key, " ", value, "\n");
  }
  absl::StrAppend(&out, kDataLine, "\n");
  out.reserve(out.size() + 8 * values_.size());
  for (double value : values_) AppendLittleEndian(value, out);

  return WriteFileAtomically(path, out);
}

absl::StatusOr<QTableFile> QTable::Load(const std::string& path, const std::string& expected_kind) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return absl::NotFoundError(absl::StrCat("cannot open Q-table file ", path));
  const std::string contents((std::istreambuf_iterator<char>(file)),
                             std::istreambuf_iterator<char>());
  if (file.bad()) return absl::DataLossError(absl::StrCat("reading ", path, " failed"));

  QTableFile result;
  std::map<std::string, std::string> header;
  size_t position = 0;
  bool found_data = false;
  for (int line_number = 0; line_number < kMaxHeaderLines && !found_data; ++line_number) {
    const size_t end = contents.find('\n', position);
    if (end == std::string::npos || end - position > kMaxHeaderLine) {
      return Invalid(path, line_number == 0 ? "not a Q-table file (no header)"
                                            : "truncated header (no 'data' line)");
    }
    const std::string line = contents.substr(position, end - position);
    position = end + 1;
    if (line_number == 0) {
      if (line != kMagic) {
        return Invalid(path,
                       absl::StrCat("not a Q-table file: the first line is not '", kMagic, "'"));
      }
      continue;
    }
    if (line == kDataLine) {
      found_data = true;
      break;
    }
    const size_t space = line.find(' ');
    if (space == std::string::npos || space == 0) {
      return Invalid(path, absl::StrCat("malformed header line '", line, "'"));
    }
    header[line.substr(0, space)] = line.substr(space + 1);
  }
  if (!found_data) return Invalid(path, "header has no 'data' line");

  result.kind = header["kind"];
  if (result.kind.empty()) return Invalid(path, "the header names no kind");
  if (result.kind != expected_kind) {
    return Invalid(path,
                   absl::StrCat("holds a '", result.kind, "' table, not '", expected_kind, "'"));
  }
  int64_t num_states = 0;
  int64_t num_actions = 0;
  if (!absl::SimpleAtoi(header["states"], &num_states) ||
      !absl::SimpleAtoi(header["actions"], &num_actions)) {
    return Invalid(path, "the header's 'states' and 'actions' must be whole numbers");
  }
  if (absl::Status size = CheckSize(num_states, num_actions); !size.ok()) {
    return Invalid(path, std::string(size.message()));
  }
  const size_t expected_bytes = 8 * static_cast<size_t>(num_states * num_actions);
  const size_t found_bytes = contents.size() - position;
  if (found_bytes != expected_bytes) {
    return Invalid(
        path, absl::StrCat(found_bytes < expected_bytes ? "truncated" : "too long", ": ",
                           num_states, " states x ", num_actions, " actions need ", expected_bytes,
                           " bytes of values, the file has ", found_bytes));
  }
  result.table = QTable(num_states, num_actions);
  for (size_t i = 0; i < result.table.values_.size(); ++i) {
    result.table.values_[i] = ReadLittleEndian(contents.data() + position + 8 * i);
  }
  for (auto& [key, value] : header) {
    if (!IsReservedKey(key)) result.metadata.emplace(key, std::move(value));
  }
  return result;
}

}  // namespace gymrpc::agents
