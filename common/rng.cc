// The algorithms follow numpy's random module: SeedSequence (bit_generator.pyx), PCG64
// (src/pcg64/pcg64.h, _pcg64.pyx) and the bounded integers of Generator.integers
// (src/distributions/distributions.c). Any deviation changes the numbers drawn.
#include "common/rng.h"

#include <array>
#include <bit>
#include <cmath>
#include <random>

namespace gymrpc {
namespace {

// PCG64's 128-bit arithmetic; GCC and Clang provide the type as an extension.
__extension__ using Uint128 = unsigned __int128;

constexpr Uint128 Make128(uint64_t hi, uint64_t lo) { return (Uint128{hi} << 64) | lo; }

// The multiplier of PCG's 128-bit LCG.
constexpr Uint128 kPcgMultiplier = Make128(0x2360ed051fc65da4ULL, 0x4385df649fccf645ULL);

// SeedSequence's hash constants (from Melissa O'Neill's seed_seq_fe).
constexpr uint32_t kInitA = 0x43b0d7e5;
constexpr uint32_t kMultA = 0x931e8875;
constexpr uint32_t kInitB = 0x8b51f9dd;
constexpr uint32_t kMultB = 0x58f38ded;
constexpr uint32_t kMixMultL = 0xca01f9dd;
constexpr uint32_t kMixMultR = 0x4973f715;
constexpr int kXShift = 16;  // Half of the 32-bit word size.
constexpr int kPoolSize = 4;

using Pool = std::array<uint32_t, kPoolSize>;

// Hashes value with the running constant, which advances on every call.
uint32_t HashMix(uint32_t value, uint32_t& hash_const) {
  value ^= hash_const;
  hash_const *= kMultA;
  value *= hash_const;
  return value ^ (value >> kXShift);
}

uint32_t Mix(uint32_t x, uint32_t y) {
  const uint32_t result = kMixMultL * x - kMixMultR * y;
  return result ^ (result >> kXShift);
}

// SeedSequence.mix_entropy without a spawn key: hashes the entropy words into the pool, then
// mixes every pool word into every other one, then folds in any words beyond the pool's size.
Pool MixEntropy(std::span<const uint32_t> entropy) {
  Pool pool;
  uint32_t hash_const = kInitA;
  for (size_t i = 0; i < pool.size(); ++i) {
    pool[i] = HashMix(i < entropy.size() ? entropy[i] : 0, hash_const);
  }
  for (size_t src = 0; src < pool.size(); ++src) {
    for (size_t dst = 0; dst < pool.size(); ++dst) {
      if (src != dst) pool[dst] = Mix(pool[dst], HashMix(pool[src], hash_const));
    }
  }
  for (size_t src = pool.size(); src < entropy.size(); ++src) {
    for (size_t dst = 0; dst < pool.size(); ++dst) {
      pool[dst] = Mix(pool[dst], HashMix(entropy[src], hash_const));
    }
  }
  return pool;
}

// SeedSequence.generate_state(4, np.uint64): eight 32-bit words cycled out of the pool, paired
// little-endian into 64-bit words (numpy views the uint32 array as uint64).
std::array<uint64_t, 4> GenerateState(const Pool& pool) {
  std::array<uint32_t, 8> words;
  uint32_t hash_const = kInitB;
  for (size_t i = 0; i < words.size(); ++i) {
    uint32_t value = pool[i % pool.size()] ^ hash_const;
    hash_const *= kMultB;
    value *= hash_const;
    words[i] = value ^ (value >> kXShift);
  }
  std::array<uint64_t, 4> state;
  for (size_t i = 0; i < state.size(); ++i) {
    state[i] = words[2 * i] | (uint64_t{words[2 * i + 1]} << 32);
  }
  return state;
}

}  // namespace

Rng::Rng(uint64_t seed) {
  // numpy splits an integer seed into 32-bit words, least significant first, as few as hold it.
  // Passing both words is the same: missing pool words hash as 0, so zero words at the end of
  // entropy no longer than the pool change nothing.
  const std::array<uint32_t, 2> words = {static_cast<uint32_t>(seed),
                                         static_cast<uint32_t>(seed >> 32)};
  Seed(words);
}

Rng Rng::FromEntropy() {
  std::random_device device;
  std::array<uint32_t, 4> entropy;
  for (uint32_t& word : entropy) word = device();
  Rng rng;
  rng.Seed(entropy);
  return rng;
}

void Rng::Seed(std::span<const uint32_t> entropy) {
  const std::array<uint64_t, 4> seed = GenerateState(MixEntropy(entropy));
  // pcg64_set_seed(state, seed, inc) with seed = {s0, s1}, inc = {s2, s3} (high word first),
  // which runs PCG's srandom_r: start at 0 with an odd increment, step, add the seed, step.
  const Uint128 inc = (Make128(seed[2], seed[3]) << 1) | 1;
  Uint128 state = inc;  // The first step from 0: 0 * multiplier + inc.
  state += Make128(seed[0], seed[1]);
  state = state * kPcgMultiplier + inc;
  state_hi_ = static_cast<uint64_t>(state >> 64);
  state_lo_ = static_cast<uint64_t>(state);
  inc_hi_ = static_cast<uint64_t>(inc >> 64);
  inc_lo_ = static_cast<uint64_t>(inc);
  has_uint32_ = false;
  uint32_ = 0;
}

uint64_t Rng::NextUint64() {
  // Step the LCG, then output XSL-RR: xor the halves, rotate by the top 6 bits.
  const Uint128 state = Make128(state_hi_, state_lo_) * kPcgMultiplier + Make128(inc_hi_, inc_lo_);
  state_hi_ = static_cast<uint64_t>(state >> 64);
  state_lo_ = static_cast<uint64_t>(state);
  return std::rotr(state_hi_ ^ state_lo_, static_cast<int>(state_hi_ >> 58));
}

uint32_t Rng::NextUint32() {
  if (has_uint32_) {
    has_uint32_ = false;
    return uint32_;
  }
  const uint64_t next = NextUint64();
  has_uint32_ = true;
  uint32_ = static_cast<uint32_t>(next >> 32);
  return static_cast<uint32_t>(next);
}

double Rng::Uniform() { return static_cast<double>(NextUint64() >> 11) * 0x1.0p-53; }

double Rng::Uniform(double low, double high) { return low + (high - low) * Uniform(); }

int64_t Rng::Integers(int64_t low, int64_t high) {
  if (low >= high) return low;
  // numpy works on the inclusive range [low, low + span_minus_one] in unsigned arithmetic.
  const uint64_t span_minus_one = static_cast<uint64_t>(high) - static_cast<uint64_t>(low) - 1;
  uint64_t offset;
  if (span_minus_one == 0) {
    offset = 0;  // One possible value: numpy draws nothing.
  } else if (span_minus_one < 0xffffffffULL) {
    offset = BoundedUint32(static_cast<uint32_t>(span_minus_one));
  } else if (span_minus_one == 0xffffffffULL) {
    offset = NextUint32();  // Every 32-bit value is in range; Lemire's method can't take it.
  } else {
    // span_minus_one == 2^64 - 1 can't happen: high is excluded.
    offset = BoundedUint64(span_minus_one);
  }
  return static_cast<int64_t>(static_cast<uint64_t>(low) + offset);
}

// Lemire's method (https://arxiv.org/abs/1805.10941): the high half of draw * span is uniform
// once draws whose low half falls below (2^32 - span) % span are rejected.
uint32_t Rng::BoundedUint32(uint32_t span_minus_one) {
  const uint32_t span = span_minus_one + 1;
  uint64_t m = uint64_t{NextUint32()} * span;
  if (static_cast<uint32_t>(m) < span) {
    // Only then can the low half be below the threshold, which costs a division to compute.
    const uint32_t threshold = (UINT32_MAX - span_minus_one) % span;
    while (static_cast<uint32_t>(m) < threshold) m = uint64_t{NextUint32()} * span;
  }
  return static_cast<uint32_t>(m >> 32);
}

uint64_t Rng::BoundedUint64(uint64_t span_minus_one) {
  const uint64_t span = span_minus_one + 1;
  Uint128 m = Uint128{NextUint64()} * span;
  if (static_cast<uint64_t>(m) < span) {
    const uint64_t threshold = (UINT64_MAX - span_minus_one) % span;
    while (static_cast<uint64_t>(m) < threshold) m = Uint128{NextUint64()} * span;
  }
  return static_cast<uint64_t>(m >> 64);
}

double Rng::Normal() {
  // Marsaglia's polar method: a uniform point in the unit disc (minus its centre) gives a normal
  // deviate. The second deviate it also yields is dropped, so that Rng has no cached state.
  double x, y, s;
  do {
    x = 2.0 * Uniform() - 1.0;
    y = 2.0 * Uniform() - 1.0;
    s = x * x + y * y;
  } while (s >= 1.0 || s == 0.0);
  return x * std::sqrt(-2.0 * std::log(s) / s);
}

double Rng::Exponential() {
  // 1 - Uniform() is in (0, 1], so the log is finite.
  return -std::log1p(-Uniform());
}

}  // namespace gymrpc
