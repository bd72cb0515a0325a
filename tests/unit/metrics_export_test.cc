// What the metrics endpoint serves beside the server's own counters: the process collector's
// standard metrics, and --metrics_address's syntax and binding (loopback unless a host is
// named; a busy port is an error, not an exception).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <ctime>
#include <map>
#include <memory>
#include <string>

#include "server/metrics_endpoint.h"
#include "server/metrics_process.h"

namespace gymrpc::server {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

std::map<std::string, double> ProcessValues() {
  std::map<std::string, double> values;
  for (const prometheus::MetricFamily& family : ProcessCollector().Collect()) {
    EXPECT_EQ(family.metric.size(), 1u) << family.name;
    const prometheus::ClientMetric& metric = family.metric.at(0);
    values[family.name] =
        family.type == prometheus::MetricType::Counter ? metric.counter.value : metric.gauge.value;
  }
  return values;
}

TEST(ProcessCollectorTest, HasTheStandardProcessMetrics) {
  std::map<std::string, double> values = ProcessValues();
  EXPECT_GT(values["process_resident_memory_bytes"], 1 << 20);
  EXPECT_GE(values["process_virtual_memory_bytes"], values["process_resident_memory_bytes"]);
  EXPECT_GE(values["process_cpu_seconds_total"], 0);
  const double now = static_cast<double>(std::time(nullptr));
  EXPECT_LE(values["process_start_time_seconds"], now + 1);
  EXPECT_GT(values["process_start_time_seconds"], now - 24 * 3600);
  EXPECT_GE(values["process_open_fds"], 3);  // stdin, stdout, stderr
  EXPECT_GE(values["process_max_fds"], values["process_open_fds"]);
  EXPECT_EQ(values.size(), 6u);
}

TEST(ProcessCollectorTest, CpuTimeGrowsWithWork) {
  const double before = ProcessValues()["process_cpu_seconds_total"];
  volatile double sink = 0;
  const std::clock_t start = std::clock();
  while (std::clock() - start < CLOCKS_PER_SEC / 20) sink = sink + 1;
  EXPECT_GT(ProcessValues()["process_cpu_seconds_total"], before);
}

TEST(MetricsAddressTest, IsLoopbackUnlessAHostIsNamed) {
  for (const char* address : {"9464", ":9464"}) {
    absl::StatusOr<MetricsAddress> parsed = ParseMetricsAddress(address);
    ASSERT_TRUE(parsed.ok()) << address << ": " << parsed.status();
    EXPECT_EQ(parsed->host, "127.0.0.1") << address;
    EXPECT_EQ(parsed->port, 9464) << address;
  }
  absl::StatusOr<MetricsAddress> any = ParseMetricsAddress("0.0.0.0:0");
  ASSERT_TRUE(any.ok()) << any.status();
  EXPECT_EQ(any->host, "0.0.0.0");
  EXPECT_EQ(any->port, 0);
  absl::StatusOr<MetricsAddress> named = ParseMetricsAddress("metrics-host.example:65535");
  ASSERT_TRUE(named.ok()) << named.status();
  EXPECT_EQ(named->host, "metrics-host.example");
}

TEST(MetricsAddressTest, MalformedAddressesSayWhatIsWrong) {
  for (const char* address : {"", "127.0.0.1:", "127.0.0.1:65536", "127.0.0.1:-1", "host:+80",
                              "127.0.0.1:80,9090", "[::1]:9464", "a b:80"}) {
    absl::StatusOr<MetricsAddress> parsed = ParseMetricsAddress(address);
    EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument) << address;
    EXPECT_THAT(std::string(parsed.status().message()),
                HasSubstr("--metrics_address '" + std::string(address) + "'"));
  }
}

TEST(MetricsEndpointTest, ListensOnTheKernelsPortAndRefusesABusyOne) {
  absl::StatusOr<std::unique_ptr<MetricsEndpoint>> endpoint =
      MetricsEndpoint::Start("127.0.0.1:0", {std::make_shared<ProcessCollector>()});
  ASSERT_TRUE(endpoint.ok()) << endpoint.status();
  EXPECT_THAT((*endpoint)->address(), MatchesRegex("127\\.0\\.0\\.1:[1-9][0-9]*"));
  EXPECT_NE((*endpoint)->address(), "127.0.0.1:0");

  absl::StatusOr<std::unique_ptr<MetricsEndpoint>> busy =
      MetricsEndpoint::Start((*endpoint)->address(), {});
  EXPECT_EQ(busy.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(busy.status().message()), HasSubstr("is the port in use"));
  EXPECT_EQ(MetricsEndpoint::Start("1.2.3.4.5:0", {}).status().code(),
            absl::StatusCode::kUnavailable);
  EXPECT_EQ(MetricsEndpoint::Start("127.0.0.1:x", {}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace gymrpc::server
