#include "rl/tensorboard/event_writer.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "rl/tensorboard/crc32c.h"
#include "rl/tensorboard/event.pb.h"

namespace gymrpc::tensorboard {
namespace {

double SecondsSinceEpoch() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string HostName() {
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) != 0) return "localhost";
  return name;
}

std::string LittleEndian64(uint64_t value) {
  std::string bytes(8, '\0');
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((value >> (8 * i)) & 0xffu);
  return bytes;
}

std::string LittleEndian32(uint32_t value) {
  std::string bytes(4, '\0');
  for (int i = 0; i < 4; ++i) bytes[i] = static_cast<char>((value >> (8 * i)) & 0xffu);
  return bytes;
}

}  // namespace

absl::StatusOr<std::unique_ptr<EventWriter>> EventWriter::Open(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    return absl::PermissionDeniedError(
        absl::StrCat("cannot create the TensorBoard directory ", dir, ": ", error.message()));
  }
  const double now = SecondsSinceEpoch();
  const std::string path = absl::StrCat(dir, "/events.out.tfevents.", static_cast<int64_t>(now),
                                        ".", HostName(), ".", getpid());
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return absl::PermissionDeniedError(absl::StrCat("cannot write ", path));
  std::unique_ptr<EventWriter> writer(new EventWriter(path, std::move(file)));
  Event version;
  version.set_wall_time(now);
  version.set_file_version("brain.Event:2");
  absl::Status written = writer->WriteRecord(version.SerializeAsString());
  if (!written.ok()) return written;
  return writer;
}

absl::Status EventWriter::AddScalar(std::string_view tag, int64_t step, double value) {
  Event event;
  event.set_wall_time(SecondsSinceEpoch());
  event.set_step(step);
  Summary::Value* scalar = event.mutable_summary()->add_value();
  scalar->set_tag(std::string(tag));
  scalar->set_simple_value(static_cast<float>(value));
  return WriteRecord(event.SerializeAsString());
}

absl::Status EventWriter::WriteRecord(const std::string& data) {
  const std::string length = LittleEndian64(data.size());
  file_ << length << LittleEndian32(MaskedCrc32c(length)) << data
        << LittleEndian32(MaskedCrc32c(data));
  file_.flush();
  if (!file_) return absl::DataLossError(absl::StrCat("writing ", path_, " failed"));
  return absl::OkStatus();
}

}  // namespace gymrpc::tensorboard
