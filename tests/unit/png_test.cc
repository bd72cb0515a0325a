#include "client_cpp/png.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stb/stb_image.h>
#include <sys/stat.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tests/scratch_dir.h"

namespace gymrpc::client {
namespace {

using ::testing::HasSubstr;

// A path in this test process's own directory.
std::string TempPath(const std::string& name) {
  static const testing::ScratchDir dir("gymrpc_png_test");  // Removed at exit.
  return dir.Path(name);
}

// A (height, width, channels) image whose every byte differs from its neighbours'.
Tensor TestImage(int64_t height, int64_t width, int64_t channels) {
  std::vector<uint8_t> values(static_cast<size_t>(height * width * channels));
  for (size_t i = 0; i < values.size(); ++i) values[i] = static_cast<uint8_t>(i * 37 + 11);
  return Tensor(DType::kUint8, {height, width, channels}, std::move(values));
}

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<uint8_t> values;
};

// The PNG at `path` as stb_image decodes it, in the channels stored in the file.
Image ReadPng(const std::string& path) {
  Image image;
  std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
      stbi_load(path.c_str(), &image.width, &image.height, &image.channels, 0), stbi_image_free);
  if (pixels == nullptr) {
    ADD_FAILURE() << "stb_image cannot read " << path << ": " << stbi_failure_reason();
    return image;
  }
  image.values.assign(pixels.get(), pixels.get() + image.width * image.height * image.channels);
  return image;
}

TEST(WritePngTest, RgbRoundTripsExactly) {
  const std::string path = TempPath("rgb.png");
  const Tensor frame = TestImage(/*height=*/3, /*width=*/5, /*channels=*/3);
  ASSERT_TRUE(WritePng(frame, path).ok());
  const Image image = ReadPng(path);
  EXPECT_EQ(image.width, 5);
  EXPECT_EQ(image.height, 3);
  EXPECT_EQ(image.channels, 3);
  EXPECT_EQ(image.values, frame.values<uint8_t>());
}

TEST(WritePngTest, RgbaRoundTripsExactly) {
  const std::string path = TempPath("rgba.png");
  const Tensor frame = TestImage(/*height=*/4, /*width=*/2, /*channels=*/4);
  ASSERT_TRUE(WritePng(frame, path).ok());
  const Image image = ReadPng(path);
  EXPECT_EQ(image.width, 2);
  EXPECT_EQ(image.height, 4);
  EXPECT_EQ(image.channels, 4);
  EXPECT_EQ(image.values, frame.values<uint8_t>());
}

TEST(WritePngTest, RowsGoTopToBottomAndPixelsLeftToRight) {
  // One red pixel at (x, y) = (2, 1) of a black 4 x 3 image.
  std::vector<uint8_t> values(4 * 3 * 3, 0);
  values[(1 * 4 + 2) * 3] = 255;
  const std::string path = TempPath("one_pixel.png");
  ASSERT_TRUE(WritePng(Tensor(DType::kUint8, {3, 4, 3}, values), path).ok());
  const Image image = ReadPng(path);
  ASSERT_EQ(image.values.size(), values.size());
  EXPECT_EQ(image.values[(1 * 4 + 2) * 3], 255);
  EXPECT_EQ(image.values, values);
}

TEST(WritePngTest, ReplacesAnExistingFile) {
  const std::string path = TempPath("replaced.png");
  ASSERT_TRUE(WritePng(TestImage(8, 8, 3), path).ok());
  const Tensor smaller = TestImage(1, 2, 3);
  ASSERT_TRUE(WritePng(smaller, path).ok());
  const Image image = ReadPng(path);
  EXPECT_EQ(image.width, 2);
  EXPECT_EQ(image.height, 1);
  EXPECT_EQ(image.values, smaller.values<uint8_t>());
}

TEST(WritePngTest, RefusesOtherDTypes) {
  const std::string path = TempPath("dtype.png");
  const Tensor floats(DType::kFloat32, {1, 1, 3}, std::vector<float>{0.1f, 0.2f, 0.3f});
  const absl::Status status = WritePng(floats, path);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("float32"));
  // Booleans are stored as uint8 but are not an image.
  const Tensor booleans(DType::kBool, {1, 1, 3}, std::vector<uint8_t>{0, 1, 0});
  EXPECT_EQ(WritePng(booleans, path).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(WritePngTest, RefusesOtherShapes) {
  const std::string path = TempPath("shape.png");
  const std::vector<std::vector<int64_t>> shapes = {{4, 3},       {2, 2, 2}, {2, 2, 1}, {2, 2, 5},
                                                    {1, 2, 2, 3}, {0, 4, 3}, {4, 0, 3}, {12}};
  for (const std::vector<int64_t>& shape : shapes) {
    const Tensor tensor(DType::kUint8, shape,
                        std::vector<uint8_t>(static_cast<size_t>(NumElements(shape)), 7));
    const absl::Status status = WritePng(tensor, path);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << ShapeString(shape);
    EXPECT_THAT(status.message(), HasSubstr(ShapeString(shape)));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(WritePngTest, UnwritablePathNamesThePathAndTheReason) {
  const std::string path = TempPath("no_such_directory") + "/frame.png";
  const absl::Status status = WritePng(TestImage(2, 2, 3), path);
  EXPECT_EQ(status.code(), absl::StatusCode::kInternal);
  EXPECT_THAT(status.message(), HasSubstr(path));
  EXPECT_THAT(status.message(), HasSubstr("No such file or directory"));
}

TEST(WritePngTest, PathThatIsADirectory) {
  const std::string path = TempPath("a_directory");
  std::filesystem::create_directories(path);
  const absl::Status status = WritePng(TestImage(2, 2, 3), path);
  EXPECT_EQ(status.code(), absl::StatusCode::kInternal);
  EXPECT_THAT(status.message(), HasSubstr(path));
  EXPECT_THAT(status.message(), HasSubstr("Is a directory"));
  EXPECT_TRUE(std::filesystem::is_directory(path));
}

TEST(WritePngTest, FullDeviceIsAnErrorAndTheDeviceStays) {
  // /dev/full accepts the open and fails the writes with ENOSPC, as a full disk does.
  const std::string path = "/dev/full";
  struct stat before {};
  if (stat(path.c_str(), &before) != 0 || !S_ISCHR(before.st_mode)) {
    GTEST_SKIP() << "no /dev/full here";
  }
  const absl::Status status = WritePng(TestImage(64, 64, 3), path);
  EXPECT_EQ(status.code(), absl::StatusCode::kInternal);
  EXPECT_THAT(status.message(), HasSubstr(path));
  EXPECT_THAT(status.message(), HasSubstr("No space left on device"));
  struct stat after {};
  EXPECT_EQ(stat(path.c_str(), &after), 0);
  EXPECT_TRUE(S_ISCHR(after.st_mode));
}

}  // namespace
}  // namespace gymrpc::client
