// MetricsEndpoint: serves metrics in Prometheus' text format at http://HOST:PORT/metrics
// (prometheus-cpp's Exposer, on civetweb threads of its own, so a scrape never waits for an io
// thread nor delays a step). --metrics_address names where.
#ifndef GYMRPC_SERVER_METRICS_ENDPOINT_H_
#define GYMRPC_SERVER_METRICS_ENDPOINT_H_

#include <prometheus/collectable.h>
#include <prometheus/exposer.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace gymrpc::server {

struct MetricsAddress {
  std::string host;
  int port = 0;
};

// "HOST:PORT", or ":PORT" and "PORT" for 127.0.0.1:PORT: loopback unless another host is named,
// as the server's own --host. An IPv4 address or a name (Debian's civetweb has no IPv6); port 0
// lets the kernel pick one. InvalidArgument, saying what is wrong, otherwise.
absl::StatusOr<MetricsAddress> ParseMetricsAddress(absl::string_view address);

class MetricsEndpoint {
 public:
  // Listens on `address` (ParseMetricsAddress's syntax) and serves `collectables`, which it
  // keeps; InvalidArgument for a malformed address, Unavailable when it cannot listen there.
  static absl::StatusOr<std::unique_ptr<MetricsEndpoint>> Start(
      absl::string_view address,
      std::vector<std::shared_ptr<prometheus::Collectable>> collectables);

  // "HOST:PORT" with the port it listens on.
  const std::string& address() const { return address_; }

 private:
  MetricsEndpoint(std::unique_ptr<prometheus::Exposer> exposer,
                  std::vector<std::shared_ptr<prometheus::Collectable>> collectables,
                  std::string address)
      : exposer_(std::move(exposer)),
        collectables_(std::move(collectables)),
        address_(std::move(address)) {}

  std::unique_ptr<prometheus::Exposer> exposer_;
  // The exposer holds weak pointers only.
  std::vector<std::shared_ptr<prometheus::Collectable>> collectables_;
  std::string address_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_METRICS_ENDPOINT_H_
