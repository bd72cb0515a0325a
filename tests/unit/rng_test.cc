#include "common/rng.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace gymrpc {
namespace {

constexpr int kDraws = 8;
template <typename T>
using Draws = std::array<T, kDraws>;

// One generator, used for these calls in this order (MIXED in rng_numpy_reference.py).
struct MixedReference {
  int64_t int6;          // g.integers(6): low half of output 0; the high half is kept.
  double random;         // g.random(): output 1, leaves the kept half alone.
  int64_t int6_again;    // g.integers(6): the kept high half of output 0.
  int64_t int_large;     // g.integers(2**40 + 7): output 2.
  int64_t int500;        // g.integers(500): low half of output 3.
  uint64_t raw;          // g.bit_generator.random_raw(): output 4.
  int64_t int500_again;  // g.integers(500): the kept high half of output 3.
  double uniform;        // g.uniform(-0.05, 0.05)
  int64_t int2pow32;     // g.integers(2**32)
  int64_t int2;          // g.integers(2)
  int64_t int_one;       // g.integers(7, 8): a single value, draws nothing.
  int64_t int2_again;    // g.integers(2)
};

// Each list is [draw(g) for _ in range(8)] for a fresh g = np.random.default_rng(seed); e.g. `raw`
// for seed 42 is the output of
//   python3 -c "import numpy as np; g = np.random.default_rng(42);
//     print([int(g.bit_generator.random_raw()) for _ in range(8)])"
struct NumpyReference {
  uint64_t seed;
  Draws<uint64_t> raw;          // g.bit_generator.random_raw()
  Draws<double> random;         // g.random()
  Draws<double> uniform;        // g.uniform(-0.05, 0.05)
  Draws<int64_t> int6;          // g.integers(6)
  Draws<int64_t> int2;          // g.integers(2)
  Draws<int64_t> int500;        // g.integers(500)
  Draws<int64_t> int_signed;    // g.integers(-10, 10)
  Draws<int64_t> int_reject32;  // g.integers(3 * 2**30): Lemire rejects 1 in 4 draws.
  Draws<int64_t> int2pow32;     // g.integers(2**32): the raw buffered 32-bit draw.
  Draws<int64_t> int_large;     // g.integers(2**40 + 7)
  Draws<int64_t> int_reject64;  // g.integers(-2**63, 2**62): 3 * 2**62 values, rejects 1 in 4.
  Draws<int64_t> int_full;      // g.integers(-2**63, 2**63 - 1)
  MixedReference mixed;
};

// Printed by tests/unit/rng_numpy_reference.py (numpy 1.24.2); regenerate rather than edit.
const NumpyReference kNumpyReferences[] = {
    {
        .seed = 0ULL,
        .raw = {11749869230777074271ULL, 4976686463289251617ULL, 755828109848996024ULL,
                304881062738325533ULL, 15002187965291974971ULL, 16837368535893154894ULL,
                11190454901533422207ULL, 13456836363123071557ULL},
        .random = {0.6369616873214543, 0.2697867137638703, 0.04097352393619469,
                   0.016527635528529094, 0.8132702392002724, 0.9127555772777217, 0.6066357757671799,
                   0.7294965609839984},
        .uniform = {0.013696168732145436, -0.02302132862361297, -0.045902647606380534,
                    -0.04834723644714709, 0.031327023920027244, 0.04127555772777218,
                    0.010663577576717986, 0.022949656098399843},
        .int6 = {5LL, 3LL, 3LL, 1LL, 1LL, 0LL, 0LL, 0LL},
        .int2 = {1LL, 1LL, 1LL, 0LL, 0LL, 0LL, 0LL, 0LL},
        .int500 = {425LL, 318LL, 255LL, 134LL, 153LL, 20LL, 37LL, 8LL},
        .int_signed = {7LL, 2LL, 0LL, -5LL, -4LL, -10LL, -9LL, -10LL},
        .int_reject32 = {2740052423LL, 2051797211LL, 1646485848LL, 131984958LL, 242365461LL,
                         53239240LL, 564575468LL, 2091914554LL},
        .int2pow32 = {3653403231LL, 2735729615LL, 2195314465LL, 1158725112LL, 1322117304LL,
                      175979945LL, 323153949LL, 70985654LL},
        .int_large = {700346781662LL, 296633628804LL, 45050865999LL, 18172327443LL, 894200084530LL,
                      1003585370540LL, 667003089285LL, 802089951229LL},
        .int_reject64 = {-410970113771970105LL, -5490857189387837096LL, -8994711239801031659LL,
                         2028268937114205420LL, 3404654365065090362LL, -830530860704709153LL,
                         869255235487527859LL, -1702288719628378161LL},
        .int_full = {2526497193922298462LL, -4246685573565524192LL, -8467543927005779785LL,
                     -8918490974116450276LL, 5778815928437199162LL, 7613996499038379085LL,
                     1967082864678646398LL, 4233464326268295748LL},
        .mixed = {.int6 = 5LL,
                  .random = 0.2697867137638703,
                  .int6_again = 3LL,
                  .int_large = 45050865999LL,
                  .int500 = 37LL,
                  .raw = 15002187965291974971ULL,
                  .int500_again = 8LL,
                  .uniform = 0.04127555772777218,
                  .int2pow32 = 2163061375LL,
                  .int2 = 1LL,
                  .int_one = 7LL,
                  .int2_again = 1LL},
    },
    {
        .seed = 42ULL,
        .raw = {14276969152011380360ULL, 8095878257575067585ULL, 15838336090824644132ULL,
                12864169557245331597ULL, 1737265434024182251ULL, 17997055833233904524ULL,
                14040549286955598961ULL, 14500327064922265408ULL},
        .random = {0.7739560485559633, 0.4388784397520523, 0.8585979199113825, 0.6973680290593639,
                   0.09417734788764953, 0.9756223516367559, 0.761139701990353, 0.7860643052769538},
        .uniform = {0.027395604855596334, -0.006112156024794771, 0.03585979199113824,
                    0.019736802905936393, -0.04058226521123505, 0.047562235163675595,
                    0.026113970199035302, 0.02860643052769539},
        .int6 = {0LL, 4LL, 3LL, 2LL, 2LL, 5LL, 0LL, 4LL},
        .int2 = {0LL, 1LL, 1LL, 0LL, 0LL, 1LL, 0LL, 1LL},
        .int500 = {44LL, 386LL, 327LL, 219LL, 216LL, 429LL, 42LL, 348LL},
        .int_signed = {-9LL, 5LL, 3LL, -2LL, -2LL, 7LL, -9LL, 3LL},
        .int_reject32 = {2493086937LL, 2108522448LL, 1413726408LL, 2765737489LL, 276850281LL,
                         2246379658LL, 648978800LL, 303366471LL},
        .int2pow32 = {383329928LL, 3324115917LL, 2811363265LL, 1884968545LL, 1859786276LL,
                      3687649986LL, 369133709LL, 2995172878LL},
        .int_large = {850973674780LL, 482551947690LL, 944038396532LL, 766764256794LL,
                      103549089076LL, 1072708119949LL, 836881952705LL, 864286843837LL},
        .int_reject64 = {-3151463343673475120LL, 424755131079222889LL, -7920422961336639120LL,
                         1307039928361923412LL, -7450912491115504434LL, -2992256438786896366LL,
                         -4093359844813091810LL, 3598475387468557827LL},
        .int_full = {5053597115156604551LL, -1127493779279708224LL, 6614964053969868323LL,
                     3640797520390555788LL, -7486106602830593558LL, 8773683796379128715LL,
                     4817177250100823152LL, 5276955028067489599LL},
        .mixed = {.int6 = 0LL,
                  .random = 0.4388784397520523,
                  .int6_again = 4LL,
                  .int_large = 944038396532LL,
                  .int500 = 42LL,
                  .raw = 1737265434024182251ULL,
                  .int500_again = 348LL,
                  .uniform = 0.047562235163675595,
                  .int2pow32 = 3160032369LL,
                  .int2 = 1LL,
                  .int_one = 7LL,
                  .int2_again = 1LL},
    },
    {
        .seed = 9223372036854788153ULL,
        .raw = {9116129000838757916ULL, 10625643075464141531ULL, 787597703341980114ULL,
                15937415839851923615ULL, 8004308596264658566ULL, 12815681987621586246ULL,
                4324588470553816016ULL, 16497820400764927934ULL},
        .random = {0.4941863433683745, 0.5760172653236889, 0.04269575705039841, 0.8639690438686173,
                   0.43391443846572697, 0.6947395126431335, 0.23443641074401056,
                   0.8943486359892504},
        .uniform = {-0.0005813656631625461, 0.007601726532368888, -0.04573042429496016,
                    0.03639690438686173, -0.0066085561534273, 0.019473951264313352,
                    -0.026556358925598947, 0.03943486359892505},
        .int6 = {5LL, 2LL, 2LL, 3LL, 1LL, 0LL, 1LL, 5LL},
        .int2 = {1LL, 0LL, 0LL, 1LL, 0LL, 0LL, 0LL, 1LL},
        .int500 = {448LL, 247LL, 248LL, 288LL, 104LL, 21LL, 86LL, 431LL},
        .int_signed = {7LL, -1LL, -1LL, 1LL, -6LL, -10LL, -7LL, 7LL},
        .int_reject32 = {1591885636LL, 1599656996LL, 674597725LL, 554374775LL, 1522035940LL,
                         1397736241LL, 132834292LL, 2237912614LL},
        .int2pow32 = {3852566044LL, 2122514182LL, 2132875995LL, 2473975316LL, 899463634LL,
                      183376880LL, 739166367LL, 3710718788LL},
        .int_large = {543363630825LL, 633337681027LL, 46944481333LL, 949944009778LL, 477093970555LL,
                      763874172431LL, 257765559588LL, 983346724562LL},
        .int_reject64 = {-1254139730256669660LL, -8632673759348290723LL, 2729689843034166903LL,
                         -3220140589656281884LL, 388389453861413876LL, 3149993263718920142LL,
                         1988047749058799617LL, -6242091804995600479LL},
        .int_full = {-107243036016017893LL, 1402271038609365722LL, -8435774333512795695LL,
                     6714043802997147806LL, -1219063440590117243LL, 3592309950766810437LL,
                     -4898783566300959793LL, 7274448363910152125LL},
        .mixed = {.int6 = 5LL,
                  .random = 0.5760172653236889,
                  .int6_again = 2LL,
                  .int_large = 46944481333LL,
                  .int500 = 86LL,
                  .raw = 8004308596264658566ULL,
                  .int500_again = 431LL,
                  .uniform = 0.019473951264313352,
                  .int2pow32 = 589048784LL,
                  .int2 = 0LL,
                  .int_one = 7LL,
                  .int2_again = 1LL},
    },
};

class RngNumpyTest : public testing::TestWithParam<NumpyReference> {};

// kDraws results of draw(rng) from a fresh Rng(seed), like each list of the reference.
template <typename T, typename DrawFn>
Draws<T> DrawFresh(uint64_t seed, DrawFn draw) {
  Rng rng(seed);
  Draws<T> out;
  for (T& value : out) value = draw(rng);
  return out;
}

TEST_P(RngNumpyTest, NextUint64MatchesRandomRaw) {
  EXPECT_EQ(DrawFresh<uint64_t>(GetParam().seed, [](Rng& rng) { return rng.NextUint64(); }),
            GetParam().raw);
}

TEST_P(RngNumpyTest, UniformMatchesRandom) {
  // Exact comparison: the doubles must be bit-identical.
  EXPECT_EQ(DrawFresh<double>(GetParam().seed, [](Rng& rng) { return rng.Uniform(); }),
            GetParam().random);
}

TEST_P(RngNumpyTest, UniformRangeMatchesUniform) {
  EXPECT_EQ(DrawFresh<double>(GetParam().seed, [](Rng& rng) { return rng.Uniform(-0.05, 0.05); }),
            GetParam().uniform);
}

TEST_P(RngNumpyTest, NextUint32MatchesBufferedDraw) {
  EXPECT_EQ(DrawFresh<int64_t>(GetParam().seed, [](Rng& rng) { return rng.NextUint32(); }),
            GetParam().int2pow32);
}

TEST_P(RngNumpyTest, IntegersMatch) {
  const NumpyReference& ref = GetParam();
  auto integers = [&ref](int64_t low, int64_t high) {
    return DrawFresh<int64_t>(ref.seed, [=](Rng& rng) { return rng.Integers(low, high); });
  };
  constexpr int64_t kMin = std::numeric_limits<int64_t>::min();
  constexpr int64_t kMax = std::numeric_limits<int64_t>::max();
  EXPECT_EQ(integers(0, 6), ref.int6);
  EXPECT_EQ(integers(0, 2), ref.int2);
  EXPECT_EQ(integers(0, 500), ref.int500);
  EXPECT_EQ(integers(-10, 10), ref.int_signed);
  EXPECT_EQ(integers(0, int64_t{3} << 30), ref.int_reject32);
  EXPECT_EQ(integers(0, int64_t{1} << 32), ref.int2pow32);
  EXPECT_EQ(integers(0, (int64_t{1} << 40) + 7), ref.int_large);
  EXPECT_EQ(integers(kMin, int64_t{1} << 62), ref.int_reject64);
  EXPECT_EQ(integers(kMin, kMax), ref.int_full);
}

// numpy keeps the unused half of a 64-bit output across Generator calls (the bit generator's
// has_uint32 / uinteger); only 32-bit draws consume it. Resetting it per Integers call, or letting
// Uniform or 64-bit draws consume or clear it, would shift every later number.
TEST_P(RngNumpyTest, MixedCallsShareTheBuffered32BitHalf) {
  const MixedReference& ref = GetParam().mixed;
  Rng rng(GetParam().seed);
  EXPECT_EQ(rng.Integers(0, 6), ref.int6);
  EXPECT_EQ(rng.Uniform(), ref.random);
  EXPECT_EQ(rng.Integers(0, 6), ref.int6_again);
  EXPECT_EQ(rng.Integers(0, (int64_t{1} << 40) + 7), ref.int_large);
  EXPECT_EQ(rng.Integers(0, 500), ref.int500);
  EXPECT_EQ(rng.NextUint64(), ref.raw);
  EXPECT_EQ(rng.Integers(0, 500), ref.int500_again);
  EXPECT_EQ(rng.Uniform(-0.05, 0.05), ref.uniform);
  EXPECT_EQ(rng.Integers(0, int64_t{1} << 32), ref.int2pow32);
  EXPECT_EQ(rng.Integers(0, 2), ref.int2);
  EXPECT_EQ(rng.Integers(7, 8), ref.int_one);
  EXPECT_EQ(rng.Integers(0, 2), ref.int2_again);
}

INSTANTIATE_TEST_SUITE_P(Seeds, RngNumpyTest, testing::ValuesIn(kNumpyReferences),
                         [](const testing::TestParamInfo<NumpyReference>& param_info) {
                           return "Seed" + std::to_string(param_info.param.seed);
                         });

TEST(RngTest, NextUint32UsesLowHalfThenKeptHighHalf) {
  Rng split(7);
  Rng whole(7);
  const uint64_t first = whole.NextUint64();
  EXPECT_EQ(split.NextUint32(), static_cast<uint32_t>(first));
  // A 64-bit draw in between neither uses nor discards the kept half.
  EXPECT_EQ(split.NextUint64(), whole.NextUint64());
  EXPECT_EQ(split.NextUint32(), static_cast<uint32_t>(first >> 32));
  whole.NextUint64();  // Output 2: the next NextUint32 splits output 3.
  split.NextUint64();
  EXPECT_EQ(split.NextUint32(), static_cast<uint32_t>(whole.NextUint64()));
}

TEST(RngTest, SameSeedGivesSameSequence) {
  Rng a(123456789);
  Rng b(123456789);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.NextUint64(), b.NextUint64()) << "draw " << i;
    ASSERT_EQ(a.Integers(0, 6), b.Integers(0, 6)) << "draw " << i;
    ASSERT_EQ(a.Uniform(), b.Uniform()) << "draw " << i;
  }
}

TEST(RngTest, DifferentSeedsDiffer) {
  const std::vector<uint64_t> seeds = {0,
                                       1,
                                       2,
                                       42,
                                       uint64_t{1} << 32,
                                       (uint64_t{1} << 63) + 12345,
                                       std::numeric_limits<uint64_t>::max()};
  std::set<std::vector<uint64_t>> sequences;
  for (uint64_t seed : seeds) {
    Rng rng(seed);
    std::vector<uint64_t> sequence;
    for (int i = 0; i < 4; ++i) sequence.push_back(rng.NextUint64());
    sequences.insert(sequence);
  }
  EXPECT_EQ(sequences.size(), seeds.size());
}

TEST(RngTest, FromEntropyGivesDistinctStreams) {
  Rng a = Rng::FromEntropy();
  Rng b = Rng::FromEntropy();
  std::vector<uint64_t> from_a, from_b;
  for (int i = 0; i < 4; ++i) {
    from_a.push_back(a.NextUint64());
    from_b.push_back(b.NextUint64());
  }
  EXPECT_NE(from_a, from_b);  // Equal with probability 2^-256.
}

TEST(RngTest, IntegersStaysInRange) {
  constexpr int64_t kMin = std::numeric_limits<int64_t>::min();
  constexpr int64_t kMax = std::numeric_limits<int64_t>::max();
  const std::vector<std::pair<int64_t, int64_t>> ranges = {
      {0, 1},
      {-1, 0},
      {0, 2},
      {0, 6},
      {-10, 10},
      {0, (int64_t{1} << 32) - 1},
      {0, int64_t{1} << 32},
      {0, (int64_t{1} << 32) + 1},
      {-(int64_t{1} << 40), int64_t{1} << 40},
      {kMin, kMin + 3},
      {kMax - 3, kMax},
      {kMin, kMax},
  };
  Rng rng(99);
  for (const auto& [low, high] : ranges) {
    for (int i = 0; i < 2000; ++i) {
      const int64_t value = rng.Integers(low, high);
      ASSERT_GE(value, low) << "[" << low << ", " << high << ")";
      ASSERT_LT(value, high) << "[" << low << ", " << high << ")";
    }
  }
}

TEST(RngTest, IntegersHitsEveryValueOfASmallRange) {
  Rng rng(5);
  std::set<int64_t> seen;
  for (int i = 0; i < 1000; ++i) seen.insert(rng.Integers(-3, 3));
  EXPECT_EQ(seen, (std::set<int64_t>{-3, -2, -1, 0, 1, 2}));
}

TEST(RngTest, IntegersWithEmptyRangeReturnsLowWithoutDrawing) {
  Rng rng(11);
  Rng reference(11);
  EXPECT_EQ(rng.Integers(4, 4), 4);
  EXPECT_EQ(rng.Integers(4, -4), 4);
  EXPECT_EQ(rng.NextUint64(), reference.NextUint64());
}

TEST(RngTest, UniformIsInUnitInterval) {
  Rng rng(3);
  double sum = 0;
  constexpr int kCount = 100000;
  for (int i = 0; i < kCount; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / kCount, 0.5, 0.01);
}

TEST(RngTest, UniformRangeIsInRange) {
  Rng rng(4);
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.Uniform(-0.05, 0.05);
    ASSERT_GE(u, -0.05);
    ASSERT_LT(u, 0.05);
  }
}

// Normal and Exponential need not match numpy; check their distribution only.
TEST(RngTest, NormalHasZeroMeanAndUnitVariance) {
  Rng rng(8);
  constexpr int kCount = 100000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < kCount; ++i) {
    const double x = rng.Normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum_sq += x * x;
  }
  EXPECT_NEAR(sum / kCount, 0.0, 0.02);
  EXPECT_NEAR(sum_sq / kCount, 1.0, 0.02);
}

TEST(RngTest, ExponentialIsNonNegativeWithUnitMean) {
  Rng rng(9);
  constexpr int kCount = 100000;
  double sum = 0;
  for (int i = 0; i < kCount; ++i) {
    const double x = rng.Exponential();
    ASSERT_TRUE(std::isfinite(x));
    ASSERT_GE(x, 0.0);
    sum += x;
  }
  EXPECT_NEAR(sum / kCount, 1.0, 0.02);
}

}  // namespace
}  // namespace gymrpc
