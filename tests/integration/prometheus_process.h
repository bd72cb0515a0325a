// PrometheusProcess: a real Prometheus (Debian's /usr/bin/prometheus) for a test, with its own
// configuration and storage in a scratch directory, listening on loopback only and scraping one
// target every second; and instant queries of its HTTP API (/api/v1/query).
#ifndef GYMRPC_TESTS_INTEGRATION_PROMETHEUS_PROCESS_H_
#define GYMRPC_TESTS_INTEGRATION_PROMETHEUS_PROCESS_H_

#include <sys/types.h>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace gymrpc::testing {

class PrometheusProcess {
 public:
  static constexpr char kBinary[] = "/usr/bin/prometheus";
  // Scrape interval, and job name of the scraped target.
  static constexpr int kScrapeSeconds = 1;
  static constexpr char kJob[] = "gymrpc";

  // Whether kBinary is there to run.
  static bool Installed();

  // Starts Prometheus with its files in `dir` (which must outlive it) scraping `target`
  // ("127.0.0.1:PORT"/metrics), and waits (up to 60 s) until it is ready.
  static absl::StatusOr<std::unique_ptr<PrometheusProcess>> Start(const std::filesystem::path& dir,
                                                                  const std::string& target);
  // SIGTERM, and SIGKILL if it has not ended within 30 s.
  ~PrometheusProcess();
  PrometheusProcess(const PrometheusProcess&) = delete;
  PrometheusProcess& operator=(const PrometheusProcess&) = delete;

  struct Sample {
    std::map<std::string, std::string> labels;
    double value = 0;
  };
  // The instant vector `promql` evaluates to, now or at `time` (seconds since the epoch).
  absl::StatusOr<std::vector<Sample>> Query(const std::string& promql,
                                            std::optional<double> time = std::nullopt) const;

  // Its log (stdout and stderr), for a failure's message.
  std::string Log() const;

 private:
  PrometheusProcess(pid_t pid, std::string address, std::filesystem::path log)
      : pid_(pid), address_(std::move(address)), log_(std::move(log)) {}

  pid_t pid_;
  std::string address_;  // "127.0.0.1:PORT" of its HTTP API
  std::filesystem::path log_;
};

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_INTEGRATION_PROMETHEUS_PROCESS_H_
