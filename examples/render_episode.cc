// Renders an episode over gRPC to PNG files: make an environment with render_mode "rgb_array",
// reset it with a seed, play random actions, and save every frame the server sends. Start a
// server first (scripts/run), then:
//   build/examples/render_episode [--target=127.0.0.1:50051] [--env=CartPole-v1] [--seed=42]
//                                 [--steps=100] [--out=frames]
// writes frames/frame_0000.png (the state after reset), frame_0001.png (after the first step),
// ... up to --steps steps or the end of the episode, whichever comes first.
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <variant>

#include "absl/strings/str_format.h"
#include "client_cpp/png.h"
#include "client_cpp/remote_env.h"
#include "gflags/gflags.h"

DEFINE_string(target, "127.0.0.1:50051", "the gymrpc-server to use");
DEFINE_string(env, "CartPole-v1", "the environment to render (one that renders rgb_array)");
DEFINE_uint64(seed, 42, "seeds the reset and the random actions");
DEFINE_int32(steps, 100, "the most steps to play");
DEFINE_string(out, "frames", "the directory the PNG files go to (created if missing)");

namespace {

// Renders the environment's current state and writes it to `dir`/frame_NNNN.png.
absl::Status SaveFrame(gymrpc::client::RemoteEnv& env, const std::filesystem::path& dir, int index,
                       std::string* description) {
  absl::StatusOr<gymrpc::RenderFrame> frame = env.Render();
  if (!frame.ok()) return frame.status();
  const auto* image = std::get_if<gymrpc::Tensor>(&*frame);
  if (image == nullptr) {
    return absl::FailedPreconditionError("the server rendered text, not an rgb_array image");
  }
  const std::string path = (dir / absl::StrFormat("frame_%04d.png", index)).string();
  if (absl::Status written = gymrpc::client::WritePng(*image, path); !written.ok()) return written;
  const auto& shape = image->shape();
  *description = absl::StrFormat("%s (%dx%d)", path, shape.size() > 1 ? shape[1] : 0,
                                 shape.empty() ? 0 : shape[0]);
  return absl::OkStatus();
}

}  // namespace

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  const std::string& target = FLAGS_target;
  const std::string& env_id = FLAGS_env;
  const std::filesystem::path out_dir = FLAGS_out;
  const uint64_t seed = FLAGS_seed;
  const int max_steps = FLAGS_steps;
  if (max_steps < 0) {
    std::cerr << "--steps must be >= 0\n";
    return 2;
  }

  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error) {
    std::cerr << "cannot create " << out_dir.string() << ": " << error.message() << "\n";
    return 1;
  }

  auto env = gymrpc::client::RemoteEnv::Make(target, env_id, {}, {.render_mode = "rgb_array"});
  if (!env.ok()) {
    std::cerr << "cannot make " << env_id << " on " << target << ": " << env.status() << "\n";
    return 1;
  }
  if (auto reset = (*env)->Reset(seed); !reset.ok()) {
    std::cerr << "reset failed: " << reset.status() << "\n";
    return 1;
  }

  std::string written;
  if (absl::Status saved = SaveFrame(**env, out_dir, 0, &written); !saved.ok()) {
    std::cerr << "frame 0: " << saved << "\n";
    return 1;
  }
  std::cout << "reset(seed=" << seed << "): wrote " << written << "\n";

  gymrpc::Rng rng(seed);
  double episode_return = 0.0;
  int steps = 0;
  bool terminated = false;
  bool truncated = false;
  while (steps < max_steps && !terminated && !truncated) {
    auto step = (*env)->Step((*env)->action_space().Sample(rng));
    if (!step.ok()) {
      std::cerr << "step " << steps + 1 << " failed: " << step.status() << "\n";
      return 1;
    }
    ++steps;
    episode_return += step->reward;
    terminated = step->terminated;
    truncated = step->truncated;
    if (absl::Status saved = SaveFrame(**env, out_dir, steps, &written); !saved.ok()) {
      std::cerr << "frame " << steps << ": " << saved << "\n";
      return 1;
    }
    std::cout << "step " << steps << ": wrote " << written << "\n";
  }

  std::cout << "wrote " << steps + 1 << " frames to " << out_dir.string() << " after " << steps
            << " steps ("
            << (terminated  ? "terminated"
                : truncated ? "truncated"
                            : "step limit reached")
            << "), return " << episode_return << "\n";
  if (absl::Status closed = (*env)->Close(); !closed.ok()) {
    std::cerr << "close failed: " << closed << "\n";
    return 1;
  }
  return 0;
}
