// The Session stream against the real server: the same answers as the unary calls, refused
// requests answered inside the stream (which goes on, whatever the client sent), and the
// binding to one handle, which a first request naming no live environment cannot make.
#include "client_cpp/session_stream.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "client_cpp/remote_env.h"
#include "common/rng.h"
#include "tests/integration/shared_server_test.h"

namespace gymrpc::client {
namespace {

using ::testing::HasSubstr;

constexpr std::chrono::seconds kTimeout(10);

class SessionStreamTest : public testing::SharedServerTest {
 protected:
  static v1::SessionRequest StepRequest(const std::string& handle, int64_t action) {
    v1::SessionRequest request;
    request.mutable_step()->set_handle(handle);
    v1::Tensor* tensor = request.mutable_step()->mutable_action();
    tensor->set_dtype(v1::DTYPE_INT64);
    tensor->add_int64_values(action);
    return request;
  }
};

TEST_F(SessionStreamTest, StreamingGivesTheUnaryAnswers) {
  for (const char* id : {"Taxi-v3", "CartPole-v1"}) {
    SCOPED_TRACE(id);
    std::unique_ptr<RemoteEnv> unary = MakeOrDie(id);
    std::unique_ptr<RemoteEnv> streaming = MakeOrDie(id, {}, {.streaming = true});
    ASSERT_TRUE(unary && streaming);
    for (uint64_t seed : {0, 7}) {
      absl::StatusOr<ResetResult> a = unary->Reset(seed);
      absl::StatusOr<ResetResult> b = streaming->Reset(seed);
      ASSERT_TRUE(a.ok() && b.ok()) << a.status() << b.status();
      EXPECT_EQ(a->observation, b->observation);
      EXPECT_EQ(a->info, b->info);
      Rng actions(seed);
      for (bool done = false; !done;) {
        const Tensor action = unary->action_space().Sample(actions);
        absl::StatusOr<StepResult> x = unary->Step(action);
        absl::StatusOr<StepResult> y = streaming->Step(action);
        ASSERT_TRUE(x.ok() && y.ok()) << x.status() << y.status();
        EXPECT_EQ(x->observation, y->observation);
        EXPECT_EQ(x->reward, y->reward);
        EXPECT_EQ(x->terminated, y->terminated);
        EXPECT_EQ(x->truncated, y->truncated);
        EXPECT_EQ(x->info, y->info);
        done = x->terminated || x->truncated;
      }
    }
  }
  std::unique_ptr<RemoteEnv> rendering =
      MakeOrDie("Taxi-v3", {}, {.render_mode = "ansi", .streaming = true});
  ASSERT_TRUE(rendering->Reset(42).ok());
  absl::StatusOr<RenderFrame> frame = rendering->Render();
  ASSERT_TRUE(frame.ok()) << frame.status();
  EXPECT_THAT(std::get<std::string>(*frame), HasSubstr("+---------+"));
}

TEST_F(SessionStreamTest, ARefusedRequestFailsAloneAndTheStreamGoesOn) {
  std::unique_ptr<RemoteEnv> env = MakeOrDie("Taxi-v3", {}, {.streaming = true});
  ASSERT_NE(env, nullptr);
  // Step before reset: refused inside the stream.
  EXPECT_EQ(env->Step(int64_t{0}).status().code(), absl::StatusCode::kFailedPrecondition);
  absl::StatusOr<ResetResult> reset = env->Reset(3);
  ASSERT_TRUE(reset.ok()) << reset.status();
  // An action outside Discrete(6) changes nothing: the next step is the first step of seed 3.
  absl::Status bad = env->Step(int64_t{9}).status();
  EXPECT_EQ(bad.code(), absl::StatusCode::kInvalidArgument);
  std::unique_ptr<RemoteEnv> reference = MakeOrDie("Taxi-v3");
  ASSERT_TRUE(reference->Reset(3).ok());
  absl::StatusOr<StepResult> a = env->Step(int64_t{1});
  absl::StatusOr<StepResult> b = reference->Step(int64_t{1});
  ASSERT_TRUE(a.ok() && b.ok()) << a.status() << b.status();
  EXPECT_EQ(a->observation, b->observation);
  // Render without a render mode: refused, and the stream still steps.
  EXPECT_EQ(env->Render().status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_TRUE(env->Step(int64_t{1}).ok());
}

TEST_F(SessionStreamTest, AStreamIsBoundToTheHandleOfItsFirstRequest) {
  std::unique_ptr<RemoteEnv> first = MakeOrDie("Taxi-v3");
  std::unique_ptr<RemoteEnv> second = MakeOrDie("Taxi-v3");
  ASSERT_TRUE(first && second);
  ASSERT_TRUE(first->Reset(0).ok());
  auto stub = v1::EnvService::NewStub(*channel_);
  v1::SessionResponse response;
  {
    SessionStream stream(*stub);
    ASSERT_TRUE(stream.Call(StepRequest(first->handle(), 0), &response, kTimeout).ok());
    ASSERT_TRUE(response.has_step());
    // Later requests may leave the handle out...
    ASSERT_TRUE(stream.Call(StepRequest("", 0), &response, kTimeout).ok());
    // ...but may not name another one.
    absl::Status other = stream.Call(StepRequest(second->handle(), 0), &response, kTimeout);
    EXPECT_EQ(other.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(other.message(), HasSubstr(first->handle()));
    EXPECT_FALSE(stream.broken());
    // An empty request is refused too, and the stream still answers.
    EXPECT_EQ(stream.Call(v1::SessionRequest(), &response, kTimeout).code(),
              absl::StatusCode::kInvalidArgument);
    EXPECT_TRUE(stream.Call(StepRequest("", 0), &response, kTimeout).ok());
  }
  {
    // A first request without a handle cannot bind the stream: it ends.
    SessionStream stream(*stub);
    absl::Status unbound = stream.Call(StepRequest("", 0), &response, kTimeout);
    EXPECT_EQ(unbound.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(unbound.message(), HasSubstr("first request"));
    EXPECT_TRUE(stream.broken());
  }
  {
    // A handle another client sends cannot be answered with more than the client's own
    // limit on a message allows: it is echoed shortened, and the stream goes on.
    SessionStream stream(*stub);
    ASSERT_TRUE(stream.Call(StepRequest(first->handle(), 0), &response, kTimeout).ok());
    absl::Status huge = stream.Call(StepRequest(std::string(3 << 20, 'h'), 0), &response, kTimeout);
    EXPECT_EQ(huge.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_LT(huge.message().size(), 1024u);
    EXPECT_THAT(huge.message(), HasSubstr("(3145728 bytes)"));
    EXPECT_TRUE(stream.Call(StepRequest("", 0), &response, kTimeout).ok());
  }
  for (const bool closed : {true, false}) {
    // A first request naming a closed handle, or one never made, cannot bind the stream, which
    // would refuse every request after it: the stream ends NOT_FOUND.
    SCOPED_TRACE(closed ? "closed" : "never made");
    SessionStream stream(*stub);
    if (closed) {
      ASSERT_TRUE(second->Close().ok());
    }
    const std::string handle = closed ? second->handle() : "0123456789abcdef0123456789abcdef";
    absl::Status unknown = stream.Call(StepRequest(handle, 0), &response, kTimeout);
    EXPECT_EQ(unknown.code(), absl::StatusCode::kNotFound) << unknown;
    EXPECT_TRUE(stream.broken());
  }
}

// A Session service that reads requests and never answers them, until the call is cancelled.
class SilentService final : public v1::EnvService::CallbackService {
  class Reactor final : public grpc::ServerBidiReactor<v1::SessionRequest, v1::SessionResponse> {
   public:
    Reactor() { StartRead(&request_); }
    void OnReadDone(bool) override {}
    void OnCancel() override { Finish(grpc::Status::CANCELLED); }
    void OnDone() override { delete this; }

   private:
    v1::SessionRequest request_;
  };

 public:
  grpc::ServerBidiReactor<v1::SessionRequest, v1::SessionResponse>* Session(
      grpc::CallbackServerContext*) override {
    return new Reactor();
  }
};

TEST(SessionStreamDeadlineTest, AMissedDeadlineCancelsTheStream) {
  SilentService service;
  int port = 0;
  std::unique_ptr<grpc::Server> server =
      grpc::ServerBuilder()
          .AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port)
          .RegisterService(&service)
          .BuildAndStart();
  ASSERT_NE(server, nullptr);
  auto stub = v1::EnvService::NewStub(
      grpc::CreateChannel(absl::StrCat("127.0.0.1:", port), grpc::InsecureChannelCredentials()));
  {
    SessionStream stream(*stub);
    v1::SessionRequest request;
    request.mutable_reset()->set_handle("any");
    v1::SessionResponse response;
    absl::Status late = stream.Call(request, &response, std::chrono::milliseconds(200));
    EXPECT_EQ(late.code(), absl::StatusCode::kDeadlineExceeded) << late;
    EXPECT_TRUE(stream.broken());
    // Every later call fails the same way, at once.
    EXPECT_EQ(stream.Call(request, &response, kTimeout).code(),
              absl::StatusCode::kDeadlineExceeded);
  }
  server->Shutdown();
}

}  // namespace
}  // namespace gymrpc::client
