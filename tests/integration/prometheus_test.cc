// A real Prometheus scrapes a real gymrpc-server under a short load, and its HTTP API gives the
// numbers the load produced: the live environments by id (a vector environment's copies
// counted), every step, and the step rate over a window of the load against the client's own
// count in that window. Skipped, saying why, when Debian's prometheus package is not installed
// (scripts/setup installs it). CTest label `prometheus`.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client_cpp/channel.h"
#include "client_cpp/remote_env.h"
#include "client_cpp/remote_vector_env.h"
#include "tests/integration/metrics_server.h"
#include "tests/integration/prometheus_process.h"
#include "tests/scratch_dir.h"

namespace gymrpc::testing {
namespace {

constexpr char kToken[] = "trainer-0123456789abcdef01234567";
// The load: one CartPole-v1 on a Session stream and a vector of 4 Taxi-v3, each stepped once
// per round, at kRoundsPerSecond for kLoadSeconds: slow enough for a busy 2-core machine to
// keep the pace, so that the rate is steady.
constexpr int kTaxis = 4;
constexpr double kRoundsPerSecond = 40;
constexpr double kLoadSeconds = 12;
constexpr int kRounds = static_cast<int>(kLoadSeconds * kRoundsPerSecond);
// The rate's window, ending kRateEndBeforeLoadEnd before the load's end: inside the load, with
// several scrapes in it.
constexpr int kRateWindowSeconds = 8;
constexpr double kRateEndBeforeLoadEnd = 1;
// Prometheus' rate is the slope between the window's first and last scrape, extrapolated to the
// window's ends; the client's count is exact. A stall of the machine near an end of the window
// bends the one and not the other.
constexpr double kRateTolerance = 0.25;
// How long Prometheus may take to scrape what the load did, on a busy machine.
constexpr auto kScrapeWait = std::chrono::seconds(60);

double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// One round of the load: when it ended, and the steps of each environment id so far.
struct Round {
  double time = 0;
  std::map<std::string, double> steps;
};

// The steps of `env_id` the client had taken at `time`.
double StepsAt(const std::vector<Round>& rounds, const std::string& env_id, double time) {
  double steps = 0;
  for (const Round& round : rounds) {
    if (round.time > time) break;
    steps = round.steps.at(env_id);
  }
  return steps;
}

// The samples of `result` by their `label`.
std::map<std::string, double> ByLabel(const std::vector<PrometheusProcess::Sample>& result,
                                      const std::string& label) {
  std::map<std::string, double> values;
  for (const PrometheusProcess::Sample& sample : result) {
    const auto it = sample.labels.find(label);
    values[it == sample.labels.end() ? "" : it->second] = sample.value;
  }
  return values;
}

// Polls `promql` until its samples by `label` are `expected`, or kScrapeWait passes; returns
// the last answer.
std::map<std::string, double> WaitForValues(const PrometheusProcess& prometheus,
                                            const std::string& promql, const std::string& label,
                                            const std::map<std::string, double>& expected) {
  std::map<std::string, double> values;
  const auto deadline = std::chrono::steady_clock::now() + kScrapeWait;
  while (std::chrono::steady_clock::now() < deadline) {
    absl::StatusOr<std::vector<PrometheusProcess::Sample>> result = prometheus.Query(promql);
    if (result.ok()) {
      values = ByLabel(*result, label);
      if (values == expected) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return values;
}

TEST(PrometheusTest, ScrapesTheStepRateAndTheLiveEnvironmentsOfALoad) {
  if (!PrometheusProcess::Installed()) {
    GTEST_SKIP() << PrometheusProcess::kBinary
                 << " is not installed: Debian's prometheus package runs this test "
                    "(scripts/setup installs it)";
  }
  ScratchDir dir("gymrpc_prometheus_test");
  const std::string tokens = dir.Path("tokens");
  std::ofstream(tokens) << kToken << "\n";
  absl::StatusOr<std::unique_ptr<MetricsServer>> server =
      MetricsServer::Start({"--auth_token_file=" + tokens});
  ASSERT_TRUE(server.ok()) << server.status();
  absl::StatusOr<std::unique_ptr<PrometheusProcess>> prometheus =
      PrometheusProcess::Start(dir.dir(), (*server)->metrics_target());
  ASSERT_TRUE(prometheus.ok()) << prometheus.status();
  // The load starts once Prometheus scrapes the server.
  ASSERT_EQ(WaitForValues(**prometheus, absl::StrCat("up{job=\"", PrometheusProcess::kJob, "\"}"),
                          "job", {{PrometheusProcess::kJob, 1}}),
            (std::map<std::string, double>{{PrometheusProcess::kJob, 1}}))
      << (*prometheus)->Log();

  const auto channel = client::MakeChannel((*server)->target(), {.auth_token = kToken});
  absl::StatusOr<std::unique_ptr<client::RemoteEnv>> cart_pole =
      client::RemoteEnv::Make(channel, "CartPole-v1", {}, {.streaming = true});
  ASSERT_TRUE(cart_pole.ok()) << cart_pole.status();
  absl::StatusOr<std::unique_ptr<client::RemoteVectorEnv>> taxis =
      client::RemoteVectorEnv::Make(channel, "Taxi-v3", kTaxis);
  ASSERT_TRUE(taxis.ok()) << taxis.status();
  ASSERT_TRUE((*cart_pole)->Reset(1, {}).ok());
  ASSERT_TRUE((*taxis)->Reset(1).ok());
  const Tensor taxi_actions = Tensor::Vector(std::vector<int64_t>{0, 1, 2, 3});

  std::vector<Round> rounds;
  Round totals{.steps = {{"CartPole-v1", 0}, {"Taxi-v3", 0}}};
  const auto start = std::chrono::steady_clock::now();
  const double load_start = Now();
  for (int i = 0; i < kRounds; ++i) {
    std::this_thread::sleep_until(start + std::chrono::duration<double>(i / kRoundsPerSecond));
    absl::StatusOr<StepResult> step = (*cart_pole)->Step(Tensor::Scalar(i % 2));
    ASSERT_TRUE(step.ok()) << step.status();
    if (step->terminated || step->truncated) {
      ASSERT_TRUE((*cart_pole)->Reset(std::nullopt, {}).ok());
    }
    ASSERT_TRUE((*taxis)->Step(taxi_actions).ok());
    totals.steps["CartPole-v1"] += 1;
    totals.steps["Taxi-v3"] += kTaxis;
    totals.time = Now();
    rounds.push_back(totals);
  }
  const double load_end = Now();
  ASSERT_GT(load_end - load_start, kRateWindowSeconds + kRateEndBeforeLoadEnd);

  // Every step, once Prometheus has scraped the last ones.
  const std::string client = "client=\"token 1\"";  // The token file's first token.
  EXPECT_EQ(WaitForValues(**prometheus, absl::StrCat("gymrpc_steps_total{", client, "}"), "env_id",
                          totals.steps),
            totals.steps);
  // The live environments by id, a vector environment counting its copies.
  const std::map<std::string, double> live = {{"CartPole-v1", 1}, {"Taxi-v3", kTaxis}};
  EXPECT_EQ(WaitForValues(**prometheus,
                          absl::StrCat("sum by (env_id) (gymrpc_environments{", client, "})"),
                          "env_id", live),
            live);

  // The step rate over a window inside the load, against the client's count in that window.
  const double rate_end = load_end - kRateEndBeforeLoadEnd;
  absl::StatusOr<std::vector<PrometheusProcess::Sample>> rates =
      (*prometheus)
          ->Query(absl::StrFormat("sum by (env_id) (rate(gymrpc_steps_total{%s}[%ds]))", client,
                                  kRateWindowSeconds),
                  rate_end);
  ASSERT_TRUE(rates.ok()) << rates.status();
  const std::map<std::string, double> rate = ByLabel(*rates, "env_id");
  for (const char* env_id : {"CartPole-v1", "Taxi-v3"}) {
    const double expected = (StepsAt(rounds, env_id, rate_end) -
                             StepsAt(rounds, env_id, rate_end - kRateWindowSeconds)) /
                            kRateWindowSeconds;
    ASSERT_TRUE(rate.contains(env_id)) << env_id;
    EXPECT_NEAR(rate.at(env_id), expected, kRateTolerance * expected) << env_id;
  }

  // The stream's steps and the vector steps, each timed once.
  const std::map<std::string, double> timed = {{"Session.Step", totals.steps["CartPole-v1"]},
                                               {"VectorStep", totals.steps["Taxi-v3"] / kTaxis}};
  EXPECT_EQ(
      WaitForValues(
          **prometheus,
          "sum by (method) "
          "(gymrpc_rpc_duration_seconds_count{code=\"OK\",method=~\"Session.Step|VectorStep\"})",
          "method", timed),
      timed);
  absl::StatusOr<std::vector<PrometheusProcess::Sample>> memory =
      (*prometheus)->Query("process_resident_memory_bytes");
  ASSERT_TRUE(memory.ok()) << memory.status();
  ASSERT_EQ(memory->size(), 1u);
  EXPECT_GT(memory->front().value, 1 << 20);

  ASSERT_TRUE((*cart_pole)->Close().ok());
  ASSERT_TRUE((*taxis)->Close().ok());
  EXPECT_EQ((*server)->Stop(), 0);
}

}  // namespace
}  // namespace gymrpc::testing
