// ServerMetrics through the code that counts: environments made and closed, steps (a vector
// step counting its copies), refusals by limit and client, idle reaps, and calls' latencies by
// method and code, read back from the registry the endpoint serves.
#include "server/metrics.h"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"
#include "server/call_tracker.h"
#include "server/env_handlers.h"
#include "server/session_store.h"
#include "wire/convert.h"

namespace gymrpc::server {
namespace {

// The value of the sample of `name` with exactly `labels` (a histogram's: its count); nullopt
// when there is none.
std::optional<double> Sample(const ServerMetrics& metrics, const std::string& name,
                             const prometheus::Labels& labels) {
  for (const prometheus::MetricFamily& family : metrics.registry()->Collect()) {
    if (family.name != name) continue;
    for (const prometheus::ClientMetric& metric : family.metric) {
      prometheus::Labels found;
      for (const prometheus::ClientMetric::Label& label : metric.label) {
        found[label.name] = label.value;
      }
      if (found != labels) continue;
      switch (family.type) {
        case prometheus::MetricType::Counter:
          return metric.counter.value;
        case prometheus::MetricType::Gauge:
          return metric.gauge.value;
        case prometheus::MetricType::Histogram:
          return static_cast<double>(metric.histogram.sample_count);
        default:
          return std::nullopt;
      }
    }
  }
  return std::nullopt;
}

class MetricsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(envs::RegisterToyTextEnvs(registry_).ok());
    ASSERT_TRUE(envs::RegisterPhysicsEnvs(registry_).ok());
  }

  // Makes `env_id` for `caller`, `num_envs` copies of it when set; returns the handle.
  std::string Make(const std::string& caller, const std::string& env_id,
                   std::optional<int> num_envs = std::nullopt) {
    v1::MakeRequest request;
    request.set_env_id(env_id);
    if (num_envs) request.set_num_envs(*num_envs);
    v1::MakeResponse response;
    const absl::Status status = handlers_.Make(caller, request, &response);
    EXPECT_TRUE(status.ok()) << status;
    return response.handle();
  }

  absl::Status Step(const std::string& caller, const std::string& handle, int64_t action) {
    v1::StepRequest request;
    request.set_handle(handle);
    wire::TensorToProto(Tensor::Scalar(action), request.mutable_action());
    v1::StepResponse response;
    return handlers_.Step(caller, request, &response);
  }

  absl::Status Reset(const std::string& caller, const std::string& handle) {
    v1::ResetRequest request;
    request.set_handle(handle);
    request.set_seed(1);
    v1::ResetResponse response;
    return handlers_.Reset(caller, request, &response);
  }

  std::optional<double> Environments(const prometheus::Labels& labels) const {
    return Sample(metrics_, "gymrpc_environments", labels);
  }
  std::optional<double> Steps(const prometheus::Labels& labels) const {
    return Sample(metrics_, "gymrpc_steps_total", labels);
  }
  std::optional<double> Refusals(const std::string& reason, const std::string& client) const {
    prometheus::Labels labels = {{"code", "RESOURCE_EXHAUSTED"}, {"reason", reason}};
    if (!client.empty()) labels["client"] = client;
    return Sample(metrics_, "gymrpc_refusals_total", labels);
  }

  envs::Registry registry_;
  ServerMetrics metrics_;
  SessionStore sessions_{{.max_sessions = 8, .max_sessions_per_owner = 5, .metrics = &metrics_}};
  EnvHandlers handlers_{registry_, sessions_, /*pool=*/nullptr, /*max_vector_copies=*/6, &metrics_};
};

TEST_F(MetricsTest, LiveEnvironmentsCountVectorCopiesByIdAndClient) {
  const std::string cart_pole = Make("token 1", "CartPole-v1");
  const std::string taxis = Make("token 2", "Taxi-v3", 3);
  Make("", "CartPole-v1");
  EXPECT_EQ(Environments({{"env_id", "CartPole-v1"}, {"client", "token 1"}}), 1);
  EXPECT_EQ(Environments({{"env_id", "Taxi-v3"}, {"client", "token 2"}}), 3);
  // The anonymous client has no client label.
  EXPECT_EQ(Environments({{"env_id", "CartPole-v1"}}), 1);

  v1::CloseResponse closed;
  v1::CloseRequest close;
  close.set_handle(taxis);
  ASSERT_TRUE(handlers_.Close("token 2", close, &closed).ok());
  close.set_handle(cart_pole);
  ASSERT_TRUE(handlers_.Close("token 1", close, &closed).ok());
  EXPECT_EQ(Environments({{"env_id", "Taxi-v3"}, {"client", "token 2"}}), 0);
  EXPECT_EQ(Environments({{"env_id", "CartPole-v1"}, {"client", "token 1"}}), 0);
  EXPECT_EQ(Environments({{"env_id", "CartPole-v1"}}), 1);
}

TEST_F(MetricsTest, StepsCountEveryCopyAndOnlyStepsTaken) {
  const std::string cart_pole = Make("token 1", "CartPole-v1");
  ASSERT_TRUE(Reset("token 1", cart_pole).ok());
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(Step("token 1", cart_pole, i % 2).ok());
  // Outside the action space: refused, not a step.
  EXPECT_FALSE(Step("token 1", cart_pole, 7).ok());
  EXPECT_EQ(Steps({{"env_id", "CartPole-v1"}, {"client", "token 1"}}), 5);

  const std::string taxis = Make("token 1", "Taxi-v3", 3);
  v1::VectorResetRequest vector_reset;
  vector_reset.set_handle(taxis);
  v1::VectorResetResponse vector_reset_response;
  ASSERT_TRUE(handlers_.VectorReset("token 1", vector_reset, &vector_reset_response).ok());
  v1::VectorStepRequest vector_step;
  vector_step.set_handle(taxis);
  wire::TensorToProto(Tensor::Vector(std::vector<int64_t>{0, 1, 2}), vector_step.mutable_actions());
  v1::VectorStepResponse vector_step_response;
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(handlers_.VectorStep("token 1", vector_step, &vector_step_response).ok());
  }
  EXPECT_EQ(Steps({{"env_id", "Taxi-v3"}, {"client", "token 1"}}), 6);

  // A Session stream's step is a step like a unary one.
  v1::SessionRequest session_step;
  session_step.mutable_step()->set_handle(cart_pole);
  wire::TensorToProto(Tensor::Scalar(int64_t{0}), session_step.mutable_step()->mutable_action());
  std::string bound;
  v1::SessionResponse session_response;
  ASSERT_TRUE(handlers_.SessionRequest("token 1", session_step, &bound, &session_response).ok());
  ASSERT_FALSE(session_response.has_error()) << session_response.error().message();
  EXPECT_EQ(Steps({{"env_id", "CartPole-v1"}, {"client", "token 1"}}), 6);
}

TEST_F(MetricsTest, RefusalsNameTheLimitAndTheClient) {
  v1::MakeRequest request;
  request.set_env_id("Taxi-v3");
  v1::MakeResponse response;
  request.set_num_envs(7);  // Above max_vector_copies (6).
  EXPECT_EQ(handlers_.Make("token 1", request, &response).code(),
            absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(Refusals("max_vector_copies", "token 1"), 1);

  for (int i = 0; i < 5; ++i) Make("token 1", "Taxi-v3");
  request.clear_num_envs();
  EXPECT_EQ(handlers_.Make("token 1", request, &response).code(),
            absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(Refusals("max_envs_per_client", "token 1"), 1);

  Make("token 2", "Taxi-v3", 3);  // The store is full: 8 of 8.
  EXPECT_EQ(handlers_.Make("token 2", request, &response).code(),
            absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(Refusals("max_envs", "token 2"), 1);
  EXPECT_EQ(Refusals("max_envs", "token 1"), std::nullopt);

  metrics_.Refused(Refusal::kMaxStreams, "");
  EXPECT_EQ(Refusals("max_streams", ""), 1);
  metrics_.Refused(Refusal::kAuthTokenFile, "");
  EXPECT_EQ(Sample(metrics_, "gymrpc_refusals_total",
                   {{"code", "UNAUTHENTICATED"}, {"reason", "auth_token_file"}}),
            1);
}

TEST_F(MetricsTest, ByteBudgetAndPerClientStreamRefusalsNameTheirFlags) {
  SessionStore store({.max_bytes = 300, .max_bytes_per_owner = 200, .metrics = &metrics_});
  // Within the total, over the client's budget; refused before anything is built.
  EXPECT_EQ(store.CheckRoom("token 1", 1, 250).code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(Refusals("max_env_bytes_per_client", "token 1"), 1);
  ASSERT_TRUE(store.Add("CartPole-v1", *registry_.Make("CartPole-v1"), "token 1", 200).ok());
  EXPECT_EQ(
      store.Add("CartPole-v1", *registry_.Make("CartPole-v1"), "token 2", 150).status().code(),
      absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(Refusals("max_env_bytes", "token 2"), 1);
  EXPECT_EQ(Refusals("max_env_bytes", "token 1"), std::nullopt);

  CallTracker tracker(/*max_streams=*/2, /*max_streams_per_client=*/1, &metrics_);
  ASSERT_TRUE(tracker.StreamOpened("token 1").ok());
  EXPECT_EQ(tracker.StreamOpened("token 1").error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(Refusals("max_streams_per_client", "token 1"), 1);
  ASSERT_TRUE(tracker.StreamOpened("token 2").ok());
  EXPECT_EQ(tracker.StreamOpened("token 3").error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(Refusals("max_streams", "token 3"), 1);
  EXPECT_EQ(Refusals("max_streams", "token 1"), std::nullopt);
  tracker.StreamClosed("token 1");
  tracker.StreamClosed("token 2");

  metrics_.Refused(Refusal::kMaxMessageBytes, "token 1");
  EXPECT_EQ(Refusals("max_message_bytes", "token 1"), 1);
}

TEST_F(MetricsTest, IdleReapsAreCountedAndLeaveTheGauge) {
  SessionStore::Clock::time_point now{};
  SessionStore store(
      {.idle_timeout = std::chrono::hours(1), .now = [&now] { return now; }, .metrics = &metrics_});
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(store.Add("CartPole-v1", *registry_.Make("CartPole-v1"), "token 3").ok());
  }
  EXPECT_EQ(Environments({{"env_id", "CartPole-v1"}, {"client", "token 3"}}), 2);
  now += std::chrono::hours(2);
  EXPECT_EQ(store.CloseIdle(), 2u);
  EXPECT_EQ(Sample(metrics_, "gymrpc_idle_reaps_total", {}), 2);
  EXPECT_EQ(Environments({{"env_id", "CartPole-v1"}, {"client", "token 3"}}), 0);
}

TEST_F(MetricsTest, OpenStreamsAreAGauge) {
  EXPECT_EQ(Sample(metrics_, "gymrpc_session_streams", {}), 0);
  metrics_.StreamOpened();
  metrics_.StreamOpened();
  metrics_.StreamClosed();
  EXPECT_EQ(Sample(metrics_, "gymrpc_session_streams", {}), 1);
}

TEST_F(MetricsTest, LatenciesAreByMethodAndCode) {
  EXPECT_EQ(MethodOfRequest("StepRequest"), "Step");
  EXPECT_EQ(MethodOfRequest("VectorStepRequest"), "VectorStep");
  RpcMetrics* step = metrics_.ForMethod("Step");
  EXPECT_EQ(metrics_.ForMethod("Step"), step);
  step->Observe(absl::StatusCode::kOk, std::chrono::microseconds(30));
  step->Observe(absl::StatusCode::kOk, std::chrono::microseconds(40));
  step->Observe(absl::StatusCode::kNotFound, std::chrono::microseconds(5));
  const std::string name = "gymrpc_rpc_duration_seconds";
  EXPECT_EQ(Sample(metrics_, name, {{"method", "Step"}, {"code", "OK"}}), 2);
  EXPECT_EQ(Sample(metrics_, name, {{"method", "Step"}, {"code", "NOT_FOUND"}}), 1);

  // Every kind of Session request is there from the start, as Session.<its unary method>.
  for (const char* method : {"Session.Reset", "Session.Step", "Session.Render",
                             "Session.VectorReset", "Session.VectorStep"}) {
    EXPECT_EQ(Sample(metrics_, name, {{"method", method}, {"code", "OK"}}), 0) << method;
  }
  v1::SessionRequest request;
  request.mutable_vector_step();
  v1::SessionResponse response;
  response.mutable_error()->set_code(static_cast<int>(absl::StatusCode::kFailedPrecondition));
  metrics_.ObserveSessionRequest(request, response, std::chrono::microseconds(10));
  EXPECT_EQ(
      Sample(metrics_, name, {{"method", "Session.VectorStep"}, {"code", "FAILED_PRECONDITION"}}),
      1);
}

TEST_F(MetricsTest, AnEnvironmentIdAndClientHaveOneSetOfCounters) {
  EnvMetrics* first = metrics_.ForEnv("Taxi-v3", "token 1");
  EXPECT_EQ(metrics_.ForEnv("Taxi-v3", "token 1"), first);
  EXPECT_NE(metrics_.ForEnv("Taxi-v3", "token 2"), first);
  EXPECT_NE(metrics_.ForEnv("CartPole-v1", "token 1"), first);
}

}  // namespace
}  // namespace gymrpc::server
