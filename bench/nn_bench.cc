// The cost of the nn module's hot paths, in float as the agents run them, single-threaded (Eigen
// without OpenMP): the rest of the machine steps environments and serves the wire.
//
// Benchmarks (one iteration each is what the name says; items_per_second counts iterations):
//   BM_TrainStep/<in>/<hidden>/<out>/<batch>  Forward, MseLoss, ZeroGrad, Backward and an Adam
//                                             step: one DQN or DDPG critic update.
//   BM_Forward/<in>/<hidden>/<out>/<batch>    Forward alone: acting (batch 1) or a target net.
//   BM_SoftUpdate/<in>/<hidden>/<out>         SoftUpdateFrom (Polyak, tau 0.005).
// <hidden> is two hidden layers of that width. Each reports allocs_per_iter, the heap allocations
// (malloc calls, which Eigen's and operator new's allocations go through) inside the timed
// loop, after a warm-up step; it is 0 unless Eigen's GEMM needs packing buffers beyond its
// stack limit (layers of several hundred units). The count needs glibc's __libc_malloc and is
// off under AddressSanitizer (which owns malloc); allocs_per_iter is then absent.
// Run: build/bench/nn_bench (add --benchmark_filter=TrainStep for the updates only).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "common/rng.h"
#include "rl/nn/adam.h"
#include "rl/nn/loss.h"
#include "rl/nn/mlp.h"

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define GYMRPC_NN_BENCH_COUNT_MALLOC 1
namespace {
std::atomic<int64_t> malloc_calls{0};
}  // namespace
extern "C" void* __libc_malloc(size_t size);
// Interposes malloc for the whole program: counts, then defers to glibc's.
extern "C" void* malloc(size_t size) {
  malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

namespace {

using gymrpc::Rng;
using gymrpc::nn::Activation;
using gymrpc::nn::Adam;
using gymrpc::nn::AdamOptions;
using gymrpc::nn::Mlp;
using gymrpc::nn::MlpConfig;

int64_t MallocCalls() {
#ifdef GYMRPC_NN_BENCH_COUNT_MALLOC
  return malloc_calls.load(std::memory_order_relaxed);
#else
  return 0;
#endif
}

void ReportAllocations(benchmark::State& state, int64_t before) {
#ifdef GYMRPC_NN_BENCH_COUNT_MALLOC
  state.counters["allocs_per_iter"] = benchmark::Counter(
      static_cast<double>(MallocCalls() - before) / static_cast<double>(state.iterations()));
#else
  (void)state;
  (void)before;
#endif
}

Mlp MakeNet(const benchmark::State& state) {
  MlpConfig config;
  config.input_size = static_cast<int>(state.range(0));
  config.hidden_sizes = {static_cast<int>(state.range(1)), static_cast<int>(state.range(1))};
  config.output_size = static_cast<int>(state.range(2));
  config.hidden_activation = Activation::kRelu;
  return *Mlp::Create(config, 42);
}

Eigen::MatrixXf RandomMatrix(Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  Eigen::MatrixXf m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = static_cast<float>(rng.Uniform(-1.0, 1.0));
  return m;
}

void BM_TrainStep(benchmark::State& state) {
  Mlp net = MakeNet(state);
  Adam adam = *Adam::Create(net, AdamOptions{});
  const Eigen::Index batch = state.range(3);
  Rng rng(1);
  const Eigen::MatrixXf x = RandomMatrix(net.input_size(), batch, rng);
  const Eigen::MatrixXf y = RandomMatrix(net.output_size(), batch, rng);
  Eigen::MatrixXf grad(net.output_size(), batch);
  const auto step = [&] {
    const Mlp::ConstMatrixMap prediction = *net.Forward(x);
    const float loss = *gymrpc::nn::MseLoss(prediction, y, grad);
    benchmark::DoNotOptimize(loss);
    net.ZeroGrad();
    benchmark::DoNotOptimize(net.Backward(grad)->data());
    if (!adam.Step(net).ok()) state.SkipWithError("Adam::Step failed");
  };
  step();  // warm-up: sizes the workspace
  const int64_t before = MallocCalls();
  for (auto _ : state) step();
  ReportAllocations(state, before);
  state.SetItemsProcessed(state.iterations());
}

void BM_Forward(benchmark::State& state) {
  Mlp net = MakeNet(state);
  const Eigen::Index batch = state.range(3);
  Rng rng(1);
  const Eigen::MatrixXf x = RandomMatrix(net.input_size(), batch, rng);
  benchmark::DoNotOptimize(net.Forward(x)->data());
  const int64_t before = MallocCalls();
  for (auto _ : state) benchmark::DoNotOptimize(net.Forward(x)->data());
  ReportAllocations(state, before);
  state.SetItemsProcessed(state.iterations());
}

void BM_SoftUpdate(benchmark::State& state) {
  const Mlp source = MakeNet(state);
  Mlp target = source;
  const int64_t before = MallocCalls();
  for (auto _ : state) {
    if (!target.SoftUpdateFrom(source, 0.005f).ok()) state.SkipWithError("SoftUpdateFrom failed");
    benchmark::DoNotOptimize(target.Parameters().data());
  }
  ReportAllocations(state, before);
  state.SetItemsProcessed(state.iterations());
}

// A CartPole DQN (SB3's 4-64-64-2) at batch 32, 64 and 256; a DDPG critic on Pendulum (3 + 1
// inputs) with SB3's 256-256 and with 400-400, about the DDPG paper's 400-300.
BENCHMARK(BM_TrainStep)
    ->ArgNames({"in", "hidden", "out", "batch"})
    ->Args({4, 64, 2, 32})
    ->Args({4, 64, 2, 64})
    ->Args({4, 64, 2, 256})
    ->Args({4, 256, 1, 256})
    ->Args({4, 400, 1, 256});
BENCHMARK(BM_Forward)
    ->ArgNames({"in", "hidden", "out", "batch"})
    ->Args({4, 64, 2, 1})
    ->Args({4, 64, 2, 64})
    ->Args({4, 256, 1, 256});
BENCHMARK(BM_SoftUpdate)->ArgNames({"in", "hidden", "out"})->Args({4, 64, 2})->Args({4, 256, 1});

}  // namespace

BENCHMARK_MAIN();
