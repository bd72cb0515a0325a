// EventWriter: TensorBoard event files of scalars (`tensorboard --logdir DIR` plots them).
// A file is a TFRecord of Event protos: each record is its length (8 bytes, little-endian),
// the length's masked CRC-32C, the serialized Event, and the Event's masked CRC-32C. The first
// Event says the format version. Each scalar is flushed as it is written, so a run that dies
// keeps what it logged and a live TensorBoard sees it at once.
#ifndef GYMRPC_RL_TENSORBOARD_EVENT_WRITER_H_
#define GYMRPC_RL_TENSORBOARD_EVENT_WRITER_H_

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace gymrpc::tensorboard {

class EventWriter {
 public:
  // Creates `dir` if needed and a new file in it, named as TensorFlow names them
  // (events.out.tfevents.<seconds>.<host>.<pid>), so several runs can share a directory.
  static absl::StatusOr<std::unique_ptr<EventWriter>> Open(const std::string& dir);

  // Appends the scalar `value` of `tag` at `step`, stamped with the current time.
  absl::Status AddScalar(std::string_view tag, int64_t step, double value);

  const std::string& path() const { return path_; }

 private:
  EventWriter(std::string path, std::ofstream file)
      : path_(std::move(path)), file_(std::move(file)) {}
  absl::Status WriteRecord(const std::string& data);

  std::string path_;
  std::ofstream file_;
};

}  // namespace gymrpc::tensorboard

#endif  // GYMRPC_RL_TENSORBOARD_EVENT_WRITER_H_
