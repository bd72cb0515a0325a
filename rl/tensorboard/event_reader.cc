#include "rl/tensorboard/event_reader.h"

#include <cstdint>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "rl/tensorboard/crc32c.h"

namespace gymrpc::tensorboard {
namespace {

uint64_t LittleEndian(std::string_view bytes) {
  uint64_t value = 0;
  for (size_t i = bytes.size(); i-- > 0;) value = (value << 8) | static_cast<uint8_t>(bytes[i]);
  return value;
}

}  // namespace

absl::StatusOr<std::vector<Event>> ReadEventFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return absl::NotFoundError(absl::StrCat("cannot read ", path));
  std::stringstream contents;
  contents << file.rdbuf();
  const std::string bytes = contents.str();
  const std::string_view all(bytes);
  std::vector<Event> events;
  size_t at = 0;
  auto damaged = [&](const char* what) {
    return absl::DataLossError(absl::StrCat(path, ": ", what, " in the record at byte ", at));
  };
  while (at < all.size()) {
    // A record: length (8 bytes), its masked CRC (4), data (length), the data's masked CRC (4).
    if (all.size() - at < 12) return damaged("a truncated header");
    const std::string_view length_bytes = all.substr(at, 8);
    if (LittleEndian(all.substr(at + 8, 4)) != MaskedCrc32c(length_bytes)) {
      return damaged("a length whose CRC does not match");
    }
    const uint64_t length = LittleEndian(length_bytes);
    if (all.size() - at - 12 < length + 4) return damaged("truncated data");
    const std::string_view data = all.substr(at + 12, length);
    if (LittleEndian(all.substr(at + 12 + length, 4)) != MaskedCrc32c(data)) {
      return damaged("data whose CRC does not match");
    }
    Event event;
    if (!event.ParseFromArray(data.data(), static_cast<int>(data.size()))) {
      return damaged("data that is not an Event");
    }
    events.push_back(std::move(event));
    at += 12 + length + 4;
  }
  return events;
}

}  // namespace gymrpc::tensorboard
