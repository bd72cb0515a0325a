// PNG files from rendered frames: what a client does with the "rgb_array" images it receives.
#ifndef GYMRPC_CLIENT_CPP_PNG_H_
#define GYMRPC_CLIENT_CPP_PNG_H_

#include <string>

#include "absl/status/status.h"
#include "common/tensor.h"

namespace gymrpc::client {

// Writes `rgb_array`, a uint8 tensor of shape (height, width, 3) (RGB) or (height, width, 4)
// (RGBA) in row-major order, as Gymnasium's render() returns it, to the PNG file `path`,
// replacing any file there. InvalidArgument for another dtype or shape (an empty image
// included); Internal, naming the path and the system's reason, when the file cannot be
// written (a file left incomplete is removed).
absl::Status WritePng(const gymrpc::Tensor& rgb_array, const std::string& path);

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_PNG_H_
