#include "wire/parse_message.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "gymrpc/v1/env_service.pb.h"

namespace gymrpc::wire {
namespace {

using ::testing::HasSubstr;

// A MakeRequest whose kwargs nest `levels` structs: {"k": {"k": ... {"k": 1}}}.
std::string NestedKwargs(int levels) {
  v1::MakeRequest request;
  request.set_env_id("Taxi-v3");
  google::protobuf::Struct* level = request.mutable_kwargs();
  for (int i = 1; i < levels; ++i) {
    level = (*level->mutable_fields())["k"].mutable_struct_value();
  }
  (*level->mutable_fields())["k"].set_number_value(1);
  return request.SerializeAsString();
}

// The bytes of a MakeRequest with `env_id`, which may be any bytes (protobuf would refuse to
// build one that is not UTF-8).
std::string MakeRequestWithId(const std::string& env_id) {
  std::string bytes = "\x0a";  // field 1 (env_id), length-delimited
  bytes += static_cast<char>(env_id.size());
  return bytes + env_id;
}

TEST(ParseMessageTest, ValidBytesParse) {
  v1::StepRequest step;
  step.set_handle("abc");
  step.mutable_action()->set_dtype(v1::DTYPE_INT64);
  step.mutable_action()->add_int64_values(3);
  v1::StepRequest parsed;
  ASSERT_TRUE(ParseMessage(step.SerializeAsString(), parsed).ok());
  EXPECT_EQ(parsed.handle(), "abc");
  EXPECT_EQ(parsed.action().int64_values(0), 3);
  // Empty bytes are the empty message.
  EXPECT_TRUE(ParseMessage("", parsed).ok());
  EXPECT_TRUE(parsed.handle().empty());
}

TEST(ParseMessageTest, MalformedBytesAreInvalidArgumentsWithTheirOffset) {
  v1::MakeRequest request;
  for (const std::string& bytes : {std::string("\xff\xff\xff"),
                                   std::string("\x0a\x10"
                                               "short"),
                                   std::string("\x00", 1), std::string("\x12\x03\x0a\x7f\x01")}) {
    const absl::Status status = ParseMessage(bytes, request);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
    EXPECT_THAT(status.message(), HasSubstr("not a valid gymrpc.v1.MakeRequest"));
    EXPECT_THAT(status.message(), HasSubstr("malformed bytes at offset"));
  }
}

TEST(ParseMessageTest, NestingIsBoundedAtAbout32LevelsOfStructs) {
  v1::MakeRequest request;
  // The request, kwargs and each Struct level's entry and Value are messages: 33 levels of
  // Struct take 1 + 3 * 33 = 100 nested messages, the most protobuf reads.
  EXPECT_TRUE(ParseMessage(NestedKwargs(33), request).ok());
  for (int levels : {34, 40, 1000}) {
    const absl::Status status = ParseMessage(NestedKwargs(levels), request);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << levels;
    EXPECT_THAT(status.message(), HasSubstr("kwargs nests messages deeper than 100 levels"));
  }
}

TEST(ParseMessageTest, StringsThatAreNotUtf8AreNamed) {
  v1::MakeRequest request;
  const absl::Status id = ParseMessage(MakeRequestWithId("Taxi\xff-v3"), request);
  EXPECT_EQ(id.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(id.message(), HasSubstr("env_id holds a string that is not valid UTF-8"));
  // A kwarg's name, deep in the request: the message names the request's field.
  v1::MakeRequest kwargs;
  (*kwargs.mutable_kwargs()->mutable_fields())["KEY"].set_number_value(1);
  std::string bytes = kwargs.SerializeAsString();
  bytes.replace(bytes.find("KEY"), 3, "K\xc3\x28");
  const absl::Status key = ParseMessage(bytes, request);
  EXPECT_EQ(key.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(key.message(), HasSubstr("kwargs holds a string that is not valid UTF-8"));
  EXPECT_THAT(key.message(), HasSubstr("FieldsEntry.key"));
}

TEST(ParseMessageTest, TheDiagnosisAgreesWithTheParse) {
  // Every prefix of a valid request: each either parses or gets a reason.
  v1::MakeRequest full;
  full.set_env_id("GridWorld-v0");
  (*full.mutable_kwargs()->mutable_fields())["map"]
      .mutable_list_value()
      ->add_values()
      ->set_string_value("S..G");
  full.set_num_envs(3);
  const std::string bytes = full.SerializeAsString();
  for (size_t n = 0; n <= bytes.size(); ++n) {
    v1::MakeRequest request;
    const absl::Status status = ParseMessage(bytes.substr(0, n), request);
    if (!status.ok()) {
      EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
      EXPECT_THAT(status.message(), HasSubstr("malformed bytes")) << n;
    }
  }
}

}  // namespace
}  // namespace gymrpc::wire
