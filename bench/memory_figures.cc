#include "bench/memory_figures.h"

#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "bench/bench_server.h"
#include "bench/resident_memory.h"
#include "client_cpp/remote_env.h"
#include "common/rng.h"
#include "common/status_macros.h"

namespace gymrpc::bench {
namespace {

constexpr uint64_t kSeed = 42;

// A fresh server and one channel to it, which every environment of the figure shares (a
// channel per environment would add the connections' memory to the environments').
class MeasuredServer {
 public:
  static absl::StatusOr<MeasuredServer> Start(const ServerStarter& start_server) {
    ASSIGN_OR_RETURN(std::unique_ptr<testing::ServerProcess> process, start_server());
    auto channel = grpc::CreateChannel(process->target(), grpc::InsecureChannelCredentials());
    return MeasuredServer(std::move(process), std::move(channel));
  }

  absl::StatusOr<std::unique_ptr<client::RemoteEnv>> Make(const std::string& env_id) const {
    return client::RemoteEnv::Make(channel_, env_id);
  }
  absl::StatusOr<int64_t> ResidentKib() const { return bench::ResidentKib(process_->pid()); }
  // Every environment made must be gone by now (their channel is this one).
  absl::Status Stop() {
    channel_.reset();
    return StopBenchServer(*process_);
  }

 private:
  MeasuredServer(std::unique_ptr<testing::ServerProcess> process,
                 std::shared_ptr<grpc::Channel> channel)
      : process_(std::move(process)), channel_(std::move(channel)) {}

  std::unique_ptr<testing::ServerProcess> process_;
  std::shared_ptr<grpc::Channel> channel_;
};

// A seeded reset and one random step: what an environment in use has allocated.
absl::Status Use(client::RemoteEnv& env, Rng& rng) {
  RETURN_IF_ERROR(env.Reset(kSeed).status());
  return env.Step(env.action_space().Sample(rng)).status();
}

Figure MemoryFigure(std::string name, double value_kib, std::string baseline, double baseline_kib,
                    int64_t samples, std::optional<double> target) {
  return Figure{
      .name = std::move(name),
      .unit = "KiB",
      .value = SingleValue(value_kib),
      .baseline = std::move(baseline),
      .baseline_value = SingleValue(baseline_kib),
      .samples = samples,
      .target_ratio_p50 = target,
      .single_value = true,
  };
}

}  // namespace

absl::StatusOr<Figure> LiveEnvMemoryFigure(const ServerStarter& start_server,
                                           const std::string& env_id, int count,
                                           const std::string& count_note) {
  if (count < 1) return absl::InvalidArgumentError("count must be positive");
  ASSIGN_OR_RETURN(MeasuredServer server, MeasuredServer::Start(start_server));
  Rng rng(kSeed);
  {
    ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteEnv> first, server.Make(env_id));
    RETURN_IF_ERROR(Use(*first, rng));
    RETURN_IF_ERROR(first->Close());
  }
  ASSIGN_OR_RETURN(const int64_t idle_kib, server.ResidentKib());

  int64_t live_kib = 0;
  {
    std::vector<std::unique_ptr<client::RemoteEnv>> envs;
    envs.reserve(count);
    for (int i = 0; i < count; ++i) {
      ASSIGN_OR_RETURN(envs.emplace_back(), server.Make(env_id));
      RETURN_IF_ERROR(Use(*envs.back(), rng));
    }
    ASSIGN_OR_RETURN(live_kib, server.ResidentKib());
    for (const auto& env : envs) RETURN_IF_ERROR(env->Close());
  }
  RETURN_IF_ERROR(server.Stop());

  return MemoryFigure(
      absl::StrCat("server_memory/", env_id), static_cast<double>(live_kib - idle_kib) / count,
      absl::StrCat("idle server RSS; ", count,
                   " environments live at once, each made, reset and stepped",
                   count_note.empty() ? "" : " (", count_note, count_note.empty() ? "" : ")"),
      static_cast<double>(idle_kib), count, std::nullopt);
}

absl::StatusOr<Figure> MakeCloseLeakFigure(const ServerStarter& start_server,
                                           const std::string& env_id, int first_cycles,
                                           int cycles) {
  if (first_cycles < 1 || cycles < first_cycles) {
    return absl::InvalidArgumentError("need 0 < first_cycles <= cycles");
  }
  ASSIGN_OR_RETURN(MeasuredServer server, MeasuredServer::Start(start_server));
  int64_t first_kib = 0;
  for (int i = 1; i <= cycles; ++i) {
    ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteEnv> env, server.Make(env_id));
    RETURN_IF_ERROR(env->Close());
    if (i == first_cycles) {
      ASSIGN_OR_RETURN(first_kib, server.ResidentKib());
    }
  }
  ASSIGN_OR_RETURN(const int64_t last_kib, server.ResidentKib());
  RETURN_IF_ERROR(server.Stop());

  return MemoryFigure(absl::StrCat("server_memory/make_close_leak/", env_id),
                      static_cast<double>(last_kib),
                      absl::StrCat("server RSS after the first ", first_cycles, " of ", cycles,
                                   " make/close cycles"),
                      static_cast<double>(first_kib), cycles, 1.05);
}

}  // namespace gymrpc::bench
