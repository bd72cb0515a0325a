// The token file's format and the bearer-token check: comments and blank lines skipped, short
// tokens refused, identities by place in the file, every malformed header refused.
#include "server/authenticator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <string>

#include "tests/scratch_dir.h"

namespace gymrpc::server {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr char kFirst[] = "0123456789abcdef-first";
constexpr char kSecond[] = "0123456789abcdef-second";

const testing::ScratchDir& Scratch() {
  static const testing::ScratchDir dir("gymrpc_authenticator_test");  // Removed at exit.
  return dir;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = Scratch().Path(name);
  std::ofstream(path) << text;
  return path;
}

// Metadata as the server sees it; the strings must outlive the map.
std::multimap<grpc::string_ref, grpc::string_ref> Metadata(const std::string& key,
                                                           const std::string& value) {
  return {{grpc::string_ref(key), grpc::string_ref(value)}};
}

TEST(AuthenticatorTest, WithoutATokenFileEveryoneIsTheSameAnonymousCaller) {
  const Authenticator none;
  EXPECT_FALSE(none.enabled());
  const std::multimap<grpc::string_ref, grpc::string_ref> no_metadata;
  absl::StatusOr<std::string> caller = none.Identify(no_metadata);
  ASSERT_TRUE(caller.ok());
  EXPECT_EQ(*caller, "");
  // A client certificate names the caller when there are no tokens.
  EXPECT_EQ(*none.Identify(no_metadata, "alice"), "certificate alice");
}

TEST(AuthenticatorTest, TokensAreIdentifiedByTheirPlaceAndNeverEchoed) {
  const std::string path =
      WriteFile("tokens_ok",
                absl::StrCat("# trainers\n\n  ", kFirst, "  \n# the other one\n", kSecond, "\n"));
  absl::StatusOr<Authenticator> auth = Authenticator::FromTokenFile(path);
  ASSERT_TRUE(auth.ok()) << auth.status();
  EXPECT_TRUE(auth->enabled());
  const std::string key = "authorization";
  const std::string first = absl::StrCat("Bearer ", kFirst);
  const std::string second = absl::StrCat("Bearer ", kSecond);
  EXPECT_EQ(*auth->Identify(Metadata(key, first)), "token 1");
  EXPECT_EQ(*auth->Identify(Metadata(key, second)), "token 2");

  const std::string wrong = absl::StrCat("Bearer ", kFirst, "x");
  const std::string prefix_only = "Bearer 0123456789abcdef";
  const std::string not_bearer = absl::StrCat("Basic ", kFirst);
  for (const std::string& value : {wrong, prefix_only, not_bearer, std::string("Bearer ")}) {
    absl::StatusOr<std::string> refused = auth->Identify(Metadata(key, value));
    EXPECT_EQ(refused.status().code(), absl::StatusCode::kUnauthenticated) << value;
    EXPECT_THAT(refused.status().message(), Not(HasSubstr(kFirst)));
  }
  const std::string other_key = "x-token";
  absl::StatusOr<std::string> missing = auth->Identify(Metadata(other_key, first));
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_THAT(missing.status().message(), HasSubstr("authorization: Bearer"));
}

TEST(AuthenticatorTest, BadTokenFilesAreRefusedWithTheReason) {
  absl::StatusOr<Authenticator> missing =
      Authenticator::FromTokenFile(Scratch().Path("no_such_token_file"));
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);

  absl::StatusOr<Authenticator> empty =
      Authenticator::FromTokenFile(WriteFile("tokens_empty", "# nothing here\n\n"));
  EXPECT_EQ(empty.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(empty.status().message(), HasSubstr("no token"));

  absl::StatusOr<Authenticator> short_token = Authenticator::FromTokenFile(
      WriteFile("tokens_short", absl::StrCat(kFirst, "\nshort-secret\n")));
  EXPECT_EQ(short_token.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(short_token.status().message(), HasSubstr("line 2"));
  EXPECT_THAT(short_token.status().message(), Not(HasSubstr("short-secret")));
}

}  // namespace
}  // namespace gymrpc::server
