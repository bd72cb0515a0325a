#include "tests/integration/prometheus_process.h"

#include <fcntl.h>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "tests/integration/child_process.h"
#include "tests/integration/http_get.h"

namespace gymrpc::testing {
namespace {

using Clock = std::chrono::steady_clock;

constexpr auto kReadyTimeout = std::chrono::seconds(60);
constexpr auto kStopTimeout = std::chrono::seconds(30);
// Tries with another port when the one picked was taken before Prometheus bound it.
constexpr int kStartAttempts = 3;

// A port that was free on 127.0.0.1 a moment ago: Prometheus takes no port 0 and tells no port.
absl::StatusOr<int> FreeLoopbackPort() {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return absl::InternalError("socket failed");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof(address);
  const bool bound = bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0 &&
                     getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0;
  close(fd);
  if (!bound) return absl::InternalError("cannot bind a loopback port");
  return ntohs(address.sin_port);
}

// The field `name` of `json`, or null.
const google::protobuf::Value* Field(const google::protobuf::Struct& json,
                                     const std::string& name) {
  const auto it = json.fields().find(name);
  return it == json.fields().end() ? nullptr : &it->second;
}

// Whether `pid` has ended (and is reaped).
bool Ended(pid_t pid) { return waitpid(pid, nullptr, WNOHANG) == pid; }

}  // namespace

bool PrometheusProcess::Installed() { return access(kBinary, X_OK) == 0; }

absl::StatusOr<std::unique_ptr<PrometheusProcess>> PrometheusProcess::Start(
    const std::filesystem::path& dir, const std::string& target) {
  const std::filesystem::path config = dir / "prometheus.yml";
  std::ofstream(config) << absl::StrFormat(
      "global:\n"
      "  scrape_interval: %ds\n"
      "  scrape_timeout: %ds\n"
      "scrape_configs:\n"
      "  - job_name: %s\n"
      "    static_configs:\n"
      "      - targets: ['%s']\n",
      kScrapeSeconds, kScrapeSeconds, kJob, target);
  const std::filesystem::path log = dir / "prometheus.log";
  std::string failures;
  for (int attempt = 0; attempt < kStartAttempts; ++attempt) {
    absl::StatusOr<int> port = FreeLoopbackPort();
    if (!port.ok()) return port.status();
    const std::string address = absl::StrCat("127.0.0.1:", *port);
    const int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0) return absl::InternalError(absl::StrCat("cannot write ", log.string()));
    const pid_t pid =
        SpawnChild({kBinary, absl::StrCat("--config.file=", config.string()),
                    absl::StrCat("--storage.tsdb.path=", (dir / "data").string()),
                    absl::StrCat("--web.listen-address=", address), "--log.level=warn"},
                   log_fd, log_fd);
    close(log_fd);
    if (pid < 0) return absl::InternalError(absl::StrCat("cannot start ", kBinary));
    std::unique_ptr<PrometheusProcess> prometheus(new PrometheusProcess(pid, address, log));
    const auto deadline = Clock::now() + kReadyTimeout;
    while (Clock::now() < deadline) {
      if (Ended(pid)) {
        prometheus->pid_ = -1;
        break;
      }
      absl::StatusOr<HttpResponse> ready = HttpGet(address, "/-/ready");
      if (ready.ok() && ready->status == 200) return prometheus;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    absl::StrAppend(&failures, "on ", address, ": ", prometheus->Log(), "\n");
  }
  return absl::InternalError(absl::StrCat("Prometheus did not become ready:\n", failures));
}

PrometheusProcess::~PrometheusProcess() {
  if (pid_ < 0) return;
  kill(pid_, SIGTERM);
  const auto deadline = Clock::now() + kStopTimeout;
  while (!Ended(pid_)) {
    if (Clock::now() > deadline) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

std::string PrometheusProcess::Log() const {
  std::ifstream file(log_);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

absl::StatusOr<std::vector<PrometheusProcess::Sample>> PrometheusProcess::Query(
    const std::string& promql, std::optional<double> time) const {
  std::string path = absl::StrCat("/api/v1/query?query=", UrlEncode(promql));
  if (time) absl::StrAppendFormat(&path, "&time=%.3f", *time);
  absl::StatusOr<HttpResponse> answer = HttpGet(address_, path);
  if (!answer.ok()) return answer.status();
  google::protobuf::Struct json;
  if (!google::protobuf::util::JsonStringToMessage(answer->body, &json).ok() ||
      answer->status != 200) {
    return absl::InternalError(
        absl::StrCat("query ", promql, ": HTTP ", answer->status, ": ", answer->body));
  }
  // {"status": "success", "data": {"resultType": "vector", "result": [{"metric": {labels},
  //  "value": [time, "value"]}, ...]}}
  const auto bad = [&] {
    return absl::InternalError(
        absl::StrCat("query ", promql, ": not an instant vector: ", answer->body));
  };
  const google::protobuf::Value* data = Field(json, "data");
  if (data == nullptr) return bad();
  const google::protobuf::Value* type = Field(data->struct_value(), "resultType");
  const google::protobuf::Value* results = Field(data->struct_value(), "result");
  if (type == nullptr || type->string_value() != "vector" || results == nullptr) return bad();
  std::vector<Sample> samples;
  for (const google::protobuf::Value& result : results->list_value().values()) {
    const google::protobuf::Value* metric = Field(result.struct_value(), "metric");
    const google::protobuf::Value* value = Field(result.struct_value(), "value");
    Sample sample;
    if (metric == nullptr || value == nullptr || value->list_value().values_size() != 2 ||
        !absl::SimpleAtod(value->list_value().values(1).string_value(), &sample.value)) {
      return bad();
    }
    for (const auto& [name, label] : metric->struct_value().fields()) {
      sample.labels[name] = label.string_value();
    }
    samples.push_back(std::move(sample));
  }
  return samples;
}

}  // namespace gymrpc::testing
