// ReadEventFile: the events of a TensorBoard event file, read as TensorFlow's TFRecord reader
// reads them (each record's length and data checked against their masked CRC-32C). For tests
// and tools that look at a run's logs without TensorBoard.
#ifndef GYMRPC_RL_TENSORBOARD_EVENT_READER_H_
#define GYMRPC_RL_TENSORBOARD_EVENT_READER_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "rl/tensorboard/event.pb.h"

namespace gymrpc::tensorboard {

// NotFound when the file cannot be read; DataLoss, naming the byte offset, for a truncated
// record, a CRC that does not match, or a record that is not an Event.
absl::StatusOr<std::vector<Event>> ReadEventFile(const std::string& path);

}  // namespace gymrpc::tensorboard

#endif  // GYMRPC_RL_TENSORBOARD_EVENT_READER_H_
