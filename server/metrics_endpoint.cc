#include "server/metrics_endpoint.h"

#include <exception>

#include "absl/algorithm/container.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace gymrpc::server {
namespace {

// Scrapes are rare and small; a second thread answers one while another is slow to read.
constexpr char kServingThreads[] = "2";

absl::Status BadAddress(absl::string_view address, absl::string_view why) {
  return absl::InvalidArgumentError(absl::StrCat("--metrics_address '", address, "': ", why,
                                                 "; expected HOST:PORT, e.g. 127.0.0.1:9464"));
}

}  // namespace

absl::StatusOr<MetricsAddress> ParseMetricsAddress(absl::string_view address) {
  const size_t colon = address.rfind(':');
  const absl::string_view host =
      colon == absl::string_view::npos ? absl::string_view() : address.substr(0, colon);
  const absl::string_view port =
      colon == absl::string_view::npos ? address : address.substr(colon + 1);
  int port_number = 0;
  if (port.empty() || !absl::c_all_of(port, absl::ascii_isdigit) ||
      !absl::SimpleAtoi(port, &port_number) || port_number > 65535) {
    return BadAddress(address, "the port is not a number in [0, 65535]");
  }
  // civetweb reads ',' as a second port and a bracketed host as IPv6, which it was built
  // without here.
  for (const char c : host) {
    if (!absl::ascii_isalnum(c) && c != '.' && c != '-') {
      return BadAddress(address, "the host is not an IPv4 address or a host name");
    }
  }
  return MetricsAddress{.host = host.empty() ? "127.0.0.1" : std::string(host),
                        .port = port_number};
}

absl::StatusOr<std::unique_ptr<MetricsEndpoint>> MetricsEndpoint::Start(
    absl::string_view address, std::vector<std::shared_ptr<prometheus::Collectable>> collectables) {
  absl::StatusOr<MetricsAddress> parsed = ParseMetricsAddress(address);
  if (!parsed.ok()) return parsed.status();
  const std::string listen = absl::StrCat(parsed->host, ":", parsed->port);
  std::unique_ptr<prometheus::Exposer> exposer;
  // civetweb reports a port it cannot bind by throwing from the Exposer's constructor.
  try {
    exposer = std::make_unique<prometheus::Exposer>(
        std::vector<std::string>{"listening_ports", listen, "num_threads", kServingThreads});
  } catch (const std::exception& error) {
    return absl::UnavailableError(
        absl::StrCat("cannot serve metrics on ", listen,
                     " (is the port in use, or the address not on this machine?): ", error.what()));
  }
  const std::vector<int> ports = exposer->GetListeningPorts();
  if (ports.empty())
    return absl::UnavailableError(absl::StrCat("no port to serve metrics on ", listen));
  for (const std::shared_ptr<prometheus::Collectable>& collectable : collectables) {
    exposer->RegisterCollectable(collectable);
  }
  return std::unique_ptr<MetricsEndpoint>(new MetricsEndpoint(
      std::move(exposer), std::move(collectables), absl::StrCat(parsed->host, ":", ports[0])));
}

}  // namespace gymrpc::server
