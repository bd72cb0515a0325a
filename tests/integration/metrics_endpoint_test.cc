// gymrpc-server's metrics over HTTP, read as a Prometheus scrape reads them: after a short
// load through the client with a token, /metrics has every metric with its type, the live
// environments and steps of the load labelled by the token's number and never the token, the
// Session stream's requests timed, a call without a token and one over --max_message_bytes
// refused by reason; Lease calls refused for want of a token or beyond --max_envs counted as
// those refusals; and an address the server cannot serve metrics on stops it before it listens.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client_cpp/channel.h"
#include "client_cpp/remote_env.h"
#include "client_cpp/remote_vector_env.h"
#include "gymrpc/v1/env_service.grpc.pb.h"
#include "tests/integration/child_process.h"
#include "tests/integration/http_get.h"
#include "tests/integration/metrics_server.h"
#include "tests/scratch_dir.h"

namespace gymrpc::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr char kFirstToken[] = "first-0123456789abcdef0123456789";
constexpr char kSecondToken[] = "second-0123456789abcdef012345678";

// The value of `series` (name and labels as the text format writes them, labels sorted) in a
// scrape; nullopt when it is not there.
std::optional<double> ValueOf(const std::string& scrape, const std::string& series) {
  for (absl::string_view line : absl::StrSplit(scrape, '\n')) {
    if (!absl::ConsumePrefix(&line, series + " ")) continue;
    double value = 0;
    if (absl::SimpleAtod(line, &value)) return value;
  }
  return std::nullopt;
}

TEST(MetricsScrapeTest, AScrapeShowsTheLoadByTokenNumberAndNeverTheToken) {
  ScratchDir dir("gymrpc_metrics_endpoint_test");
  const std::string tokens = dir.Path("tokens");
  std::ofstream(tokens) << kFirstToken << "\n" << kSecondToken << "\n";
  absl::StatusOr<std::unique_ptr<MetricsServer>> server =
      MetricsServer::Start({"--auth_token_file=" + tokens, "--max_message_bytes=4096"});
  ASSERT_TRUE(server.ok()) << server.status();

  const auto channel = client::MakeChannel((*server)->target(), {.auth_token = kSecondToken});
  absl::StatusOr<std::unique_ptr<client::RemoteEnv>> cart_pole =
      client::RemoteEnv::Make(channel, "CartPole-v1", {}, {.streaming = true});
  ASSERT_TRUE(cart_pole.ok()) << cart_pole.status();
  ASSERT_TRUE((*cart_pole)->Reset(1, {}).ok());
  for (int i = 0; i < 3; ++i) ASSERT_TRUE((*cart_pole)->Step(Tensor::Scalar(i % 2)).ok());
  absl::StatusOr<std::unique_ptr<client::RemoteVectorEnv>> taxis =
      client::RemoteVectorEnv::Make(channel, "Taxi-v3", 4);
  ASSERT_TRUE(taxis.ok()) << taxis.status();
  ASSERT_TRUE((*taxis)->Reset(1).ok());
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE((*taxis)->Step(Tensor::Vector(std::vector<int64_t>{0, 1, 2, 3})).ok());
  }
  const auto no_token = client::MakeChannel((*server)->target());
  EXPECT_EQ(client::RemoteEnv::Make(no_token, "Taxi-v3").status().code(),
            absl::StatusCode::kUnauthenticated);
  // Over --max_message_bytes but under twice it, so the server reads and refuses it itself.
  EXPECT_EQ(client::RemoteEnv::Make(channel, "CartPole-v1", {{"padding", std::string(6000, 'x')}})
                .status()
                .code(),
            absl::StatusCode::kResourceExhausted);

  absl::StatusOr<HttpResponse> scrape = HttpGet((*server)->metrics_target(), "/metrics");
  ASSERT_TRUE(scrape.ok()) << scrape.status();
  ASSERT_EQ(scrape->status, 200) << scrape->body;
  const std::string& text = scrape->body;
  for (const char* type :
       {"gymrpc_environments gauge", "gymrpc_steps_total counter",
        "gymrpc_rpc_duration_seconds histogram", "gymrpc_refusals_total counter",
        "gymrpc_session_streams gauge", "gymrpc_idle_reaps_total counter",
        "process_resident_memory_bytes gauge", "process_cpu_seconds_total counter"}) {
    EXPECT_THAT(text, HasSubstr(absl::StrCat("# TYPE ", type, "\n")));
  }
  EXPECT_EQ(ValueOf(text, R"(gymrpc_environments{client="token 2",env_id="CartPole-v1"})"), 1);
  EXPECT_EQ(ValueOf(text, R"(gymrpc_environments{client="token 2",env_id="Taxi-v3"})"), 4);
  EXPECT_EQ(ValueOf(text, R"(gymrpc_steps_total{client="token 2",env_id="CartPole-v1"})"), 3);
  EXPECT_EQ(ValueOf(text, R"(gymrpc_steps_total{client="token 2",env_id="Taxi-v3"})"), 8);
  EXPECT_EQ(ValueOf(text, R"(gymrpc_rpc_duration_seconds_count{code="OK",method="Session.Step"})"),
            3);
  EXPECT_EQ(ValueOf(text, R"(gymrpc_rpc_duration_seconds_count{code="OK",method="VectorStep"})"),
            2);
  EXPECT_EQ(ValueOf(text, "gymrpc_session_streams"), 1);
  EXPECT_EQ(
      ValueOf(text, R"(gymrpc_refusals_total{code="UNAUTHENTICATED",reason="auth_token_file"})"),
      1);
  EXPECT_EQ(ValueOf(text, R"(gymrpc_refusals_total{client="token 2",code="RESOURCE_EXHAUSTED",)"
                          R"(reason="max_message_bytes"})"),
            1);
  EXPECT_GT(ValueOf(text, "process_resident_memory_bytes").value_or(0), 1 << 20);
  EXPECT_THAT(text, Not(HasSubstr(kFirstToken)));
  EXPECT_THAT(text, Not(HasSubstr(kSecondToken)));

  ASSERT_TRUE((*cart_pole)->Close().ok());
  ASSERT_TRUE((*taxis)->Close().ok());
  EXPECT_EQ((*server)->Stop(), 0);
}

// The status a Lease call ends with when the server refuses it (it sends no lease then).
grpc::Status RefusedLease(v1::EnvService::Stub& stub) {
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReader<v1::LeaseResponse>> reader =
      stub.Lease(&context, v1::LeaseRequest());
  v1::LeaseResponse lease;
  if (reader->Read(&lease)) return grpc::Status(grpc::StatusCode::INTERNAL, "a lease was opened");
  return reader->Finish();
}

TEST(MetricsScrapeTest, LeasesRefusedForWantOfATokenOrBeyondMaxEnvsAreCounted) {
  ScratchDir dir("gymrpc_metrics_endpoint_test");
  const std::string tokens = dir.Path("tokens");
  std::ofstream(tokens) << kFirstToken << "\n";
  absl::StatusOr<std::unique_ptr<MetricsServer>> server =
      MetricsServer::Start({"--auth_token_file=" + tokens, "--max_envs=1"});
  ASSERT_TRUE(server.ok()) << server.status();

  const auto stub = v1::EnvService::NewStub(
      client::MakeChannel((*server)->target(), {.auth_token = kFirstToken}));
  grpc::ClientContext held_context;
  std::unique_ptr<grpc::ClientReader<v1::LeaseResponse>> held =
      stub->Lease(&held_context, v1::LeaseRequest());
  v1::LeaseResponse lease;
  ASSERT_TRUE(held->Read(&lease));
  EXPECT_EQ(RefusedLease(*stub).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  const auto no_token = v1::EnvService::NewStub(client::MakeChannel((*server)->target()));
  EXPECT_EQ(RefusedLease(*no_token).error_code(), grpc::StatusCode::UNAUTHENTICATED);

  absl::StatusOr<HttpResponse> scrape = HttpGet((*server)->metrics_target(), "/metrics");
  ASSERT_TRUE(scrape.ok()) << scrape.status();
  ASSERT_EQ(scrape->status, 200) << scrape->body;
  const std::string& text = scrape->body;
  EXPECT_EQ(
      ValueOf(
          text,
          R"(gymrpc_refusals_total{client="token 1",code="RESOURCE_EXHAUSTED",reason="max_envs"})"),
      1);
  EXPECT_EQ(
      ValueOf(text, R"(gymrpc_refusals_total{code="UNAUTHENTICATED",reason="auth_token_file"})"),
      1);

  held_context.TryCancel();
  while (held->Read(&lease)) {
  }
  EXPECT_EQ(held->Finish().error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ((*server)->Stop(), 0);
}

// Runs the server with `flags` until it exits (within 30 s); returns its exit code and stderr.
std::pair<int, std::string> RunToExit(const ScratchDir& dir, std::vector<std::string> flags) {
  const std::string log = dir.Path("stderr");
  const int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  std::vector<std::string> args = {GYMRPC_SERVER_PATH, "--host=127.0.0.1", "--port=0"};
  args.insert(args.end(), flags.begin(), flags.end());
  const pid_t pid = SpawnChild(args, /*stdout_fd=*/log_fd, log_fd);
  close(log_fd);
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (waitpid(pid, &status, WNOHANG) != pid) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::stringstream text;
  text << std::ifstream(log).rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status), text.str()};
}

TEST(MetricsScrapeTest, AnAddressItCannotServeOnStopsTheServerBeforeItListens) {
  ScratchDir dir("gymrpc_metrics_endpoint_test");
  const auto [malformed_code, malformed_log] = RunToExit(dir, {"--metrics_address=127.0.0.1:x"});
  EXPECT_EQ(malformed_code, 1);
  EXPECT_THAT(malformed_log, HasSubstr("--metrics_address '127.0.0.1:x'"));

  // A port already taken.
  const int holder = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof(address);
  ASSERT_EQ(bind(holder, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  ASSERT_EQ(listen(holder, 1), 0);
  ASSERT_EQ(getsockname(holder, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const std::string busy = absl::StrCat("127.0.0.1:", ntohs(address.sin_port));
  const auto [busy_code, busy_log] = RunToExit(dir, {"--metrics_address=" + busy});
  close(holder);
  EXPECT_EQ(busy_code, 1);
  EXPECT_THAT(busy_log, HasSubstr("cannot serve metrics on " + busy));
  EXPECT_THAT(busy_log, Not(HasSubstr("listening on")));
}

}  // namespace
}  // namespace gymrpc::testing
