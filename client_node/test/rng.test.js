'use strict';
// Rng against numpy: every expected number below was drawn by numpy 1.24's
// np.random.default_rng(seed) (bit_generator.random_raw, integers, random, uniform), so the Node
// agent's actions are the ones examples/random_agent.py draws.

const assert = require('node:assert/strict');
const { describe, it } = require('node:test');
const { Rng } = require('../rng');

describe('Rng', () => {
  it('seeds PCG64 through SeedSequence as numpy does', () => {
    const firstOutputs = [
      [0, [0xa30febcfd9c2825fn, 0x4510bdf882d9d721n, 0x0a7d3da94ecde8b8n]],
      [42, [0xc621fbcd16d92688n, 0x705a5661a791ffc1n, 0xdbcd12c26eda1624n]],
      // A seed of two 32-bit words.
      [2n ** 63n + 12345n, [0x7e82ff06e5a17e1cn, 0x9375de147f211adbn, 0x0aee1bf0359cb9d2n]],
    ];
    for (const [seed, expected] of firstOutputs) {
      const rng = new Rng(seed);
      assert.deepEqual(expected.map(() => rng.nextUint64()), expected, `seed ${seed}`);
    }
  });

  it('draws Discrete(6) actions as default_rng(42).integers(6) does', () => {
    const rng = new Rng(42);
    const draws = Array.from({ length: 20 }, () => rng.integers(0, 6));
    assert.deepEqual(draws, [0, 4, 3, 2, 2, 5, 0, 4, 1, 0, 3, 5, 4, 4, 4, 4, 3, 0, 5, 2]);
  });

  it('keeps the 32-bit buffer across other draws and covers every range path', () => {
    const rng = new Rng(7);
    assert.equal(rng.integers(0, 6), 5);
    assert.equal(rng.random(), 0.8972138009695755);
    assert.equal(rng.integers(0, 6), 3);  // The half kept from before random().
    assert.equal(rng.integers(0, 2 ** 40), 852875435924);  // 64-bit Lemire.
    assert.equal(rng.integers(0, 6), 5);
    assert.equal(rng.integers(-5, 5), -3);
    assert.equal(rng.integers(0, 2 ** 32), 238506309);  // Every 32-bit value: no rejection.
    assert.equal(rng.integers(10 ** 12, 10 ** 12 + 3), 10 ** 12);
    assert.equal(rng.uniform(-2, 2), 1.4942137815850476);
    assert.equal(rng.integers(-(2n ** 63n), 2n ** 63n - 1n), -9126244311063483281n);
  });

  it('draws random() from the top 53 bits', () => {
    const rng = new Rng(1);
    assert.deepEqual([rng.random(), rng.random(), rng.random()],
                     [0.5118216247002567, 0.9504636963259353, 0.14415961271963373]);
  });

  it('refuses seeds outside [0, 2^64) and empty ranges', () => {
    assert.throws(() => new Rng(-1), RangeError);
    assert.throws(() => new Rng(2n ** 64n), RangeError);
    assert.throws(() => new Rng(0.5), RangeError);
    assert.throws(() => new Rng(1).integers(3, 3), RangeError);
  });
});
