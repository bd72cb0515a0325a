#include "server/listen_address.h"

#include <algorithm>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace gymrpc::server {
namespace {

constexpr absl::string_view kUnixScheme = "unix:";

absl::Status BadEntry(absl::string_view entry, absl::string_view why) {
  return absl::InvalidArgumentError(
      absl::StrCat("--listen entry \"", entry, "\" ", why,
                   "; expected unix:PATH or HOST:PORT, comma-separated"));
}

absl::StatusOr<ListenAddress> ParseOne(absl::string_view entry) {
  if (entry.empty()) return BadEntry(entry, "is empty");
  if (absl::StartsWith(entry, kUnixScheme)) {
    absl::string_view path = entry.substr(kUnixScheme.size());
    // unix:///abs/path is the URI form of unix:/abs/path.
    if (absl::StartsWith(path, "//")) path.remove_prefix(2);
    if (path.empty()) return BadEntry(entry, "has no socket path");
    return ListenAddress{.uri = absl::StrCat(kUnixScheme, path), .unix_socket = true};
  }
  const size_t colon = entry.rfind(':');
  if (colon == absl::string_view::npos) return BadEntry(entry, "has no port");
  absl::string_view host = entry.substr(0, colon);
  const absl::string_view port_text = entry.substr(colon + 1);
  if (absl::StartsWith(host, "[") && absl::EndsWith(host, "]")) {
    host = host.substr(1, host.size() - 2);
  } else if (absl::StrContains(host, ':')) {
    return BadEntry(entry, "is an IPv6 address without brackets ([ADDRESS]:PORT)");
  }
  if (host.empty()) return BadEntry(entry, "has no host");
  int port = 0;
  if (port_text.empty() || !std::all_of(port_text.begin(), port_text.end(), absl::ascii_isdigit) ||
      !absl::SimpleAtoi(port_text, &port) || port > 65535) {
    return BadEntry(entry, "has no port in [0, 65535]");
  }
  return ListenAddress{.uri = std::string(entry), .unix_socket = false};
}

}  // namespace

absl::StatusOr<std::vector<ListenAddress>> ParseListenAddresses(absl::string_view list) {
  std::vector<ListenAddress> addresses;
  for (const absl::string_view entry : absl::StrSplit(list, ',')) {
    absl::StatusOr<ListenAddress> address = ParseOne(entry);
    if (!address.ok()) return address.status();
    addresses.push_back(*std::move(address));
  }
  return addresses;
}

std::string ListeningName(const ListenAddress& address, int selected_port) {
  if (address.unix_socket) return address.uri;
  return absl::StrCat(address.uri.substr(0, address.uri.rfind(':') + 1), selected_port);
}

}  // namespace gymrpc::server
