#include "client_cpp/png.h"

#include <stb/stb_image_write.h>
#include <sys/stat.h>

#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <system_error>
#include <variant>
#include <vector>

#include "absl/strings/str_cat.h"

namespace gymrpc::client {
namespace {

// Where stb's encoder sends the PNG: our own FILE*, so that every write error is seen (stb's
// stbi_write_png ignores the results of fwrite and fclose) and its errno kept.
struct FileSink {
  std::FILE* file = nullptr;
  int error = 0;  // The errno of the first failed write, 0 while all went well.
};

void WriteToSink(void* context, void* data, int size) {
  auto* sink = static_cast<FileSink*>(context);
  if (sink->error != 0 || size <= 0) return;
  errno = 0;
  if (std::fwrite(data, 1, static_cast<size_t>(size), sink->file) != static_cast<size_t>(size)) {
    sink->error = errno != 0 ? errno : EIO;
  }
}

absl::Status WriteError(const std::string& path, int error) {
  return absl::InternalError(absl::StrCat("cannot write PNG file \"", path,
                                          "\": ", std::generic_category().message(error)));
}

}  // namespace

absl::Status WritePng(const gymrpc::Tensor& rgb_array, const std::string& path) {
  const std::vector<int64_t>& shape = rgb_array.shape();
  const auto* values = std::get_if<std::vector<uint8_t>>(&rgb_array.storage());
  if (rgb_array.dtype() != DType::kUint8 || shape.size() != 3 || (shape[2] != 3 && shape[2] != 4) ||
      values == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat(
        "a PNG image needs a uint8 tensor of shape (height, width, 3) or (height, width, 4); got ",
        DTypeName(rgb_array.dtype()), " of shape ", ShapeString(shape)));
  }
  const int64_t height = shape[0];
  const int64_t width = shape[1];
  const int64_t channels = shape[2];
  if (height <= 0 || width <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("a PNG image needs at least one pixel; got shape ", ShapeString(shape)));
  }
  // stb counts in int: a row's bytes and the whole image must fit.
  if (width * channels > INT_MAX || height > INT_MAX / (width * channels)) {
    return absl::InvalidArgumentError(
        absl::StrCat("image of shape ", ShapeString(shape), " is too large for a PNG file"));
  }
  if (static_cast<int64_t>(values->size()) != height * width * channels) {
    return absl::InvalidArgumentError(
        absl::StrCat("tensor of shape ", ShapeString(shape), " holds ", values->size(), " values"));
  }

  FileSink sink;
  errno = 0;
  sink.file = std::fopen(path.c_str(), "wb");
  if (sink.file == nullptr) return WriteError(path, errno != 0 ? errno : EIO);
  // Only a regular file is removed after a failed write, never a device such as /dev/full.
  struct stat file_status {};
  const bool regular_file =
      fstat(fileno(sink.file), &file_status) == 0 && S_ISREG(file_status.st_mode);
  const int encoded = stbi_write_png_to_func(WriteToSink, &sink, static_cast<int>(width),
                                             static_cast<int>(height), static_cast<int>(channels),
                                             values->data(), static_cast<int>(width * channels));
  errno = 0;
  if (std::fclose(sink.file) != 0 && sink.error == 0) sink.error = errno != 0 ? errno : EIO;
  if (encoded == 0 || sink.error != 0) {
    if (regular_file) std::remove(path.c_str());
    if (encoded == 0) {
      return absl::InternalError(absl::StrCat("cannot encode a PNG image of shape ",
                                              ShapeString(shape), " for \"", path, "\""));
    }
    return WriteError(path, sink.error);
  }
  return absl::OkStatus();
}

}  // namespace gymrpc::client
