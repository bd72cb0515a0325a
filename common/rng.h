// Rng: the random number generator of our environments, numpy-compatible bit for bit.
#ifndef GYMRPC_COMMON_RNG_H_
#define GYMRPC_COMMON_RNG_H_

#include <cstdint>
#include <span>

namespace gymrpc {

// numpy's np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed))), the generator that
// Gymnasium's `np_random(seed)` builds for `env.reset(seed=...)`.
//
// Why numpy compatibility matters: a client that seeds one of our environments must see the same
// episode as the Python Gymnasium environment seeded the same way, so that results can be
// reproduced and compared across the two implementations, and our environments can be tested
// against Gymnasium's draw for draw. That needs the same seeding (SeedSequence), the same bit
// generator (PCG64 XSL-RR 128/64) and the same way of turning its output into numbers.
//
// NextUint64, NextUint32, Uniform and Integers match numpy exactly; Uniform(low, high) does too
// unless the compiler fuses its multiply and add into an FMA (-ffp-contract=fast on a target with
// FMA instructions, which baseline x86-64 lacks). Normal and Exponential do not use numpy's
// ziggurat tables, so they draw different numbers than numpy does.
//
// Not thread-safe. A copy continues from the same state, so it draws the same numbers.
class Rng {
 public:
  // Seeds like numpy: SeedSequence(seed) -> PCG64. Rng(s) draws what np.random.default_rng(s)
  // draws.
  explicit Rng(uint64_t seed);

  // Seeded from std::random_device with 128 bits of entropy, as numpy does for
  // default_rng(None) (for reset() without a seed).
  static Rng FromEntropy();

  // The next 64-bit output of PCG64: BitGenerator.random_raw().
  uint64_t NextUint64();

  // numpy's buffered 32-bit draw: uses the low half of a 64-bit output and keeps the high half
  // for the next call. Only NextUint32 (and Integers over 32-bit ranges) use or reset that
  // buffer, so it survives calls to NextUint64, Uniform and 64-bit Integers, as in numpy.
  uint32_t NextUint32();

  // Generator.random(): uniform on [0, 1), from the top 53 bits of one 64-bit output.
  double Uniform();

  // Generator.uniform(low, high): low + (high - low) * Uniform().
  double Uniform(double low, double high);

  // Generator.integers(low, high) with its defaults (int64, endpoint=False): uniform on
  // [low, high), by numpy's algorithm: Lemire's bounded method on the buffered 32-bit draw when
  // the range fits in 32 bits, on 64-bit draws otherwise. Requires low < high; a range of one
  // value draws nothing. Returns low without drawing if low >= high.
  int64_t Integers(int64_t low, int64_t high);

  // Standard normal by the Marsaglia polar method on Uniform(); differs from numpy's draws.
  double Normal();

  // Standard exponential by inversion, -log1p(-Uniform()); differs from numpy's draws.
  double Exponential();

 private:
  // Unseeded; FromEntropy seeds it right away.
  Rng() = default;

  // Seeds from SeedSequence(entropy), where entropy holds the 32-bit words of the seed, least
  // significant first (how numpy splits an integer seed).
  void Seed(std::span<const uint32_t> entropy);

  // Lemire's method: uniform on [0, span_minus_one], with 0 < span_minus_one < 2^32 - 1.
  uint32_t BoundedUint32(uint32_t span_minus_one);
  // Lemire's method: uniform on [0, span_minus_one], with 2^32 - 1 < span_minus_one < 2^64 - 1.
  uint64_t BoundedUint64(uint64_t span_minus_one);

  // PCG64's 128-bit LCG state and odd increment, each as (high, low) 64-bit halves so the header
  // needs no compiler extension.
  uint64_t state_hi_ = 0;
  uint64_t state_lo_ = 0;
  uint64_t inc_hi_ = 0;
  uint64_t inc_lo_ = 0;
  // The kept high half of the last 64-bit output NextUint32 split, if has_uint32_.
  bool has_uint32_ = false;
  uint32_t uint32_ = 0;
};

}  // namespace gymrpc

#endif  // GYMRPC_COMMON_RNG_H_
