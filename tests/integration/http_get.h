// HttpGet: the smallest HTTP client the metrics tests need, for a scrape of the server's
// /metrics and for Prometheus' HTTP API on loopback. HTTP/1.0, so that the server closes the
// connection after its answer and the body is all that follows the headers (no chunking).
#ifndef GYMRPC_TESTS_INTEGRATION_HTTP_GET_H_
#define GYMRPC_TESTS_INTEGRATION_HTTP_GET_H_

#include <chrono>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace gymrpc::testing {

struct HttpResponse {
  int status = 0;
  std::string body;
};

// GET `path` (with its query, already encoded) from `address`, "IPV4:PORT"; the whole exchange
// within `timeout`. Unavailable when the connection fails or times out.
absl::StatusOr<HttpResponse> HttpGet(const std::string& address, const std::string& path,
                                     std::chrono::milliseconds timeout = std::chrono::seconds(10));

// `text` percent-encoded for a URL's query (every byte but letters, digits and -._~).
std::string UrlEncode(absl::string_view text);

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_INTEGRATION_HTTP_GET_H_
