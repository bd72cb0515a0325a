'use strict';
// Rng: numpy's np.random.default_rng(seed), bit for bit, in BigInt arithmetic: SeedSequence,
// PCG64 (XSL-RR 128/64) and the draws of Generator.integers, .random and .uniform. It is the
// twin of the C++ server's common/rng.cc; with it the Node agent draws the same actions from a
// seed as examples/random_agent.py (numpy) and examples/random_agent.cc do.

const MASK32 = 0xffffffffn;
const MASK64 = (1n << 64n) - 1n;
const MASK128 = (1n << 128n) - 1n;
// The multiplier of PCG's 128-bit LCG.
const PCG_MULTIPLIER = (0x2360ed051fc65da4n << 64n) | 0x4385df649fccf645n;

// SeedSequence's hash constants (from Melissa O'Neill's seed_seq_fe).
const INIT_A = 0x43b0d7e5;
const MULT_A = 0x931e8875;
const INIT_B = 0x8b51f9dd;
const MULT_B = 0x58f38ded;
const MIX_MULT_L = 0xca01f9dd;
const MIX_MULT_R = 0x4973f715;
const POOL_SIZE = 4;

// SeedSequence's mixing works on uint32 words: Math.imul multiplies modulo 2^32, and >>> 0
// reads a result as unsigned.
function hashMix(value, hash) {
  let mixed = (value ^ hash.constant) >>> 0;
  hash.constant = Math.imul(hash.constant, MULT_A) >>> 0;
  mixed = Math.imul(mixed, hash.constant) >>> 0;
  return (mixed ^ (mixed >>> 16)) >>> 0;
}

function mix(x, y) {
  const result = (Math.imul(MIX_MULT_L, x) - Math.imul(MIX_MULT_R, y)) >>> 0;
  return (result ^ (result >>> 16)) >>> 0;
}

// SeedSequence(entropy).generate_state(4, np.uint64) for entropy words, least significant
// first; returns four 64-bit BigInts.
function seedSequenceState(entropy) {
  const hash = { constant: INIT_A };
  const pool = [];
  for (let i = 0; i < POOL_SIZE; ++i) {
    pool.push(hashMix(i < entropy.length ? entropy[i] : 0, hash));
  }
  for (let src = 0; src < POOL_SIZE; ++src) {
    for (let dst = 0; dst < POOL_SIZE; ++dst) {
      if (src !== dst) pool[dst] = mix(pool[dst], hashMix(pool[src], hash));
    }
  }
  for (let src = POOL_SIZE; src < entropy.length; ++src) {
    for (let dst = 0; dst < POOL_SIZE; ++dst) {
      pool[dst] = mix(pool[dst], hashMix(entropy[src], hash));
    }
  }
  // Eight words cycled out of the pool, paired little-endian into 64-bit words.
  let constant = INIT_B;
  const words = [];
  for (let i = 0; i < 8; ++i) {
    let value = (pool[i % POOL_SIZE] ^ constant) >>> 0;
    constant = Math.imul(constant, MULT_B) >>> 0;
    value = Math.imul(value, constant) >>> 0;
    words.push(BigInt((value ^ (value >>> 16)) >>> 0));
  }
  return [0, 1, 2, 3].map((i) => words[2 * i] | (words[2 * i + 1] << 32n));
}

// A seed as the BigInt numpy takes: an integer in [0, 2^64).
function toSeed(seed) {
  if (typeof seed !== 'bigint' && !Number.isSafeInteger(seed)) {
    throw new RangeError(`a seed is an integer in [0, 2^64); got ${seed}`);
  }
  const value = BigInt(seed);
  if (value < 0n || value > MASK64) {
    throw new RangeError(`a seed is an integer in [0, 2^64); got ${seed}`);
  }
  return value;
}

class Rng {
  // Rng(seed) draws what np.random.default_rng(seed) draws (seed: a number or a BigInt).
  constructor(seed) {
    const value = toSeed(seed);
    // numpy splits an integer seed into 32-bit words; a zero high word changes nothing.
    const [s0, s1, s2, s3] = seedSequenceState([Number(value & MASK32), Number(value >> 32n)]);
    // pcg64_set_seed: PCG's srandom_r from state 0 with an odd increment.
    this.increment = (((s2 << 64n) | s3) << 1n | 1n) & MASK128;
    let state = (this.increment + ((s0 << 64n) | s1)) & MASK128;
    state = (state * PCG_MULTIPLIER + this.increment) & MASK128;
    this.state = state;
    // numpy's 32-bit draws use half of a 64-bit output and keep the other half for the next.
    this.kept32 = null;
  }

  // The next 64-bit output, a BigInt: BitGenerator.random_raw().
  nextUint64() {
    this.state = (this.state * PCG_MULTIPLIER + this.increment) & MASK128;
    const high = this.state >> 64n;
    const xored = (high ^ this.state) & MASK64;
    const rotation = high >> 58n;
    return ((xored >> rotation) | (xored << ((64n - rotation) & 63n))) & MASK64;
  }

  // The next 32-bit output (a BigInt), buffered as numpy buffers it.
  nextUint32() {
    if (this.kept32 !== null) {
      const kept = this.kept32;
      this.kept32 = null;
      return kept;
    }
    const next = this.nextUint64();
    this.kept32 = next >> 32n;
    return next & MASK32;
  }

  // Generator.random(): uniform on [0, 1) from the top 53 bits of a 64-bit output.
  random() {
    return Number(this.nextUint64() >> 11n) * 2 ** -53;
  }

  // Generator.uniform(low, high): low + (high - low) * random().
  uniform(low, high) {
    return low + (high - low) * this.random();
  }

  // Generator.integers(low, high): uniform on [low, high), by numpy's algorithm (Lemire's
  // method on 32-bit draws when the range fits in 32 bits, on 64-bit draws otherwise). Returns
  // a number when low and high are numbers, a BigInt when either is one.
  integers(low, high) {
    const asBigInt = typeof low === 'bigint' || typeof high === 'bigint';
    const lowest = BigInt(low);
    const spanMinusOne = BigInt(high) - lowest - 1n;
    if (spanMinusOne < 0n) throw new RangeError(`integers(${low}, ${high}): low >= high`);
    let offset;
    if (spanMinusOne === 0n) {
      offset = 0n;  // One possible value: numpy draws nothing.
    } else if (spanMinusOne < MASK32) {
      offset = this.bounded(spanMinusOne, 32n, () => this.nextUint32());
    } else if (spanMinusOne === MASK32) {
      offset = this.nextUint32();  // Every 32-bit value is in range.
    } else {
      offset = this.bounded(spanMinusOne, 64n, () => this.nextUint64());
    }
    const value = lowest + offset;
    return asBigInt ? value : Number(value);
  }

  // Lemire's method (arXiv:1805.10941) on `bits`-bit draws: uniform on [0, spanMinusOne]. The
  // high half of draw * span is uniform once draws whose low half falls below
  // (2^bits - span) % span are rejected.
  bounded(spanMinusOne, bits, draw) {
    const mask = (1n << bits) - 1n;
    const span = spanMinusOne + 1n;
    let product = draw() * span;
    if ((product & mask) < span) {
      const threshold = (mask - spanMinusOne) % span;
      while ((product & mask) < threshold) product = draw() * span;
    }
    return product >> bits;
  }
}

module.exports = { Rng };
