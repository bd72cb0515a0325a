#include "envs/kwargs.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gymrpc::envs {
namespace {

using ::testing::HasSubstr;

const std::vector<KwargSpec>& Specs() {
  static const auto* specs = new std::vector<KwargSpec>{
      {.name = "slippery", .type = KwargType::kBool, .default_value = false, .description = "s"},
      {.name = "size", .type = KwargType::kInt, .default_value = 4, .description = "n", .min = 2},
      {.name = "reward",
       .type = KwargType::kDouble,
       .default_value = -1.0,
       .description = "r",
       .min = -10,
       .max = 10},
      {.name = "preset",
       .type = KwargType::kString,
       .default_value = "a",
       .description = "p",
       .choices = {"a", "b"}},
      {.name = "probs",
       .type = KwargType::kDoubleList,
       .default_value = List{1.0},
       .description = "q",
       .min = 0,
       .max = 1},
      {.name = "rows", .type = KwargType::kStringList, .default_value = List{}, .description = "m"},
      {.name = "grid",
       .type = KwargType::kStringList,
       .default_value = List{},
       .description = "g",
       .max_items = 3,
       .max_string_bytes = 4},
      {.name = "label",
       .type = KwargType::kString,
       .default_value = "",
       .description = "l",
       .max_string_bytes = 8},
  };
  return *specs;
}

std::string ErrorOf(const Struct& given) {
  absl::StatusOr<Kwargs> parsed = Kwargs::Parse("Test-v0", Specs(), given);
  EXPECT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument);
  return std::string(parsed.status().message());
}

TEST(KwargsTest, DefaultsFillWhatIsNotGiven) {
  absl::StatusOr<Kwargs> kwargs = Kwargs::Parse("Test-v0", Specs(), {{"size", 7}});
  ASSERT_TRUE(kwargs.ok()) << kwargs.status();
  EXPECT_EQ(kwargs->GetInt("size"), 7);
  EXPECT_TRUE(kwargs->WasGiven("size"));
  EXPECT_FALSE(kwargs->WasGiven("reward"));
  EXPECT_EQ(kwargs->GetDouble("reward"), -1.0);
  EXPECT_FALSE(kwargs->GetBool("slippery"));
  EXPECT_EQ(kwargs->GetString("preset"), "a");
  EXPECT_EQ(kwargs->GetDoubleList("probs"), std::vector<double>{1.0});
  EXPECT_TRUE(kwargs->GetStringList("rows").empty());
}

TEST(KwargsTest, AnExplicitNullTakesTheDefaultAsPythonsNoneDoes) {
  absl::StatusOr<Kwargs> kwargs = Kwargs::Parse("Test-v0", Specs(), {{"reward", Value()}});
  ASSERT_TRUE(kwargs.ok()) << kwargs.status();
  EXPECT_FALSE(kwargs->WasGiven("reward"));
  EXPECT_EQ(kwargs->GetDouble("reward"), -1.0);
}

TEST(KwargsTest, UnknownKeyNamesTheKeyAndTheAcceptedOnes) {
  const std::string message = ErrorOf({{"slipery", true}});
  EXPECT_THAT(message, HasSubstr("Test-v0"));
  EXPECT_THAT(message, HasSubstr("unknown kwarg 'slipery'"));
  EXPECT_THAT(message, HasSubstr("slippery, size, reward, preset, probs, rows, grid, label"));
}

TEST(KwargsTest, WrongTypesAreRefusedWithTheExpectedType) {
  EXPECT_THAT(ErrorOf({{"slippery", 1}}), HasSubstr("'slippery' must be a bool"));
  EXPECT_THAT(ErrorOf({{"size", 2.5}}), HasSubstr("'size' must be an int"));
  EXPECT_THAT(ErrorOf({{"reward", "high"}}), HasSubstr("'reward' must be a double"));
  EXPECT_THAT(ErrorOf({{"probs", List{1.0, "x"}}}), HasSubstr("'probs' must be a list of double"));
  EXPECT_THAT(ErrorOf({{"rows", List{"ab", 3}}}), HasSubstr("'rows' must be a list of string"));
}

TEST(KwargsTest, ValuesOutOfRangeOrChoiceAreRefused) {
  EXPECT_THAT(ErrorOf({{"size", 1}}), HasSubstr("'size' must be >= 2, got 1"));
  EXPECT_THAT(ErrorOf({{"reward", 11.0}}), HasSubstr("'reward' must be in [-10, 10], got 11"));
  EXPECT_THAT(ErrorOf({{"probs", List{0.5, 1.5}}}), HasSubstr("'probs' must be in [0, 1]"));
  EXPECT_THAT(ErrorOf({{"preset", "c"}}), HasSubstr("'preset' must be one of a, b"));
  EXPECT_THAT(ErrorOf({{"reward", std::numeric_limits<double>::quiet_NaN()}}), HasSubstr("finite"));
}

TEST(KwargsTest, ValuesJustOutOfRangeAreShownExactly) {
  // 6 significant digits would show 10 + 1e-9 as the bound itself, "got 10".
  EXPECT_THAT(ErrorOf({{"reward", 10.000000001}}),
              HasSubstr("'reward' must be in [-10, 10], got 10.000000001"));
  EXPECT_THAT(ErrorOf({{"probs", List{0.5, 1.0 + 1e-12}}}), HasSubstr("got 1.000000000001"));
}

TEST(KwargsTest, ListsAndStringsOverTheirLimitsAreRefused) {
  EXPECT_THAT(ErrorOf({{"grid", List{"a", "b", "c", "d"}}}),
              HasSubstr("'grid' may have at most 3 values, got 4"));
  EXPECT_THAT(ErrorOf({{"grid", List{"abcd", "abcde"}}}),
              HasSubstr("'grid' may have strings of at most 4 bytes, but value 1 has 5"));
  EXPECT_THAT(ErrorOf({{"label", "123456789"}}),
              HasSubstr("'label' may have at most 8 bytes, got 9"));
  EXPECT_TRUE(Kwargs::Parse("Test-v0", Specs(), {{"grid", List{"abcd", "", "ab"}}}).ok());
  EXPECT_TRUE(Kwargs::Parse("Test-v0", Specs(), {{"label", "12345678"}}).ok());
}

TEST(KwargsTest, WhatTheClientSentIsEchoedShortened) {
  const std::string huge(100000, 'x');
  for (const Struct& given : std::vector<Struct>{{{huge, 1}},
                                                 {{"preset", huge}},
                                                 {{"label", huge}},
                                                 {{"size", List(10000, Value(huge))}},
                                                 {{"slippery", Struct{{huge, huge}}}}}) {
    const std::string message = ErrorOf(given);
    EXPECT_LT(message.size(), 400u) << message.substr(0, 400);
    EXPECT_THAT(message, HasSubstr("..."));
  }
}

TEST(KwargsTest, ResetOptionsAreCheckedAsKwargsAreAndSaySo) {
  auto error_of = [](const Struct& given) {
    const absl::Status status =
        Kwargs::Validate("Test-v0", Specs(), given, ArgumentKind::kResetOption);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
    return std::string(status.message());
  };
  EXPECT_THAT(error_of({{"lo", 0}}), HasSubstr("Test-v0: unknown reset option 'lo'; accepted "
                                               "reset options: slippery, size, reward"));
  EXPECT_THAT(error_of({{"size", 2.5}}), HasSubstr("Test-v0: reset option 'size' must be an int"));
  EXPECT_THAT(error_of({{"reward", 11.0}}),
              HasSubstr("Test-v0: reset option 'reward' must be in [-10, 10], got 11"));
  EXPECT_THAT(error_of({{"preset", "c"}}), HasSubstr("reset option 'preset' must be one of a, b"));
  EXPECT_THAT(error_of({{"probs", List{0.5, std::numeric_limits<double>::infinity()}}}),
              HasSubstr("reset option 'probs' must be a finite number"));
  // Gymnasium's float(None) refuses a null option, where a null kwarg takes the default.
  EXPECT_THAT(error_of({{"reward", Value()}}),
              HasSubstr("reset option 'reward' must be a double, got null (null)"));
  EXPECT_TRUE(Kwargs::Validate("Test-v0", Specs(), {{"reward", 2.0}, {"size", 3}},
                               ArgumentKind::kResetOption)
                  .ok());
}

TEST(KwargsTest, AnIdThatDeclaresNoneSaysSo) {
  EXPECT_THAT(
      std::string(
          Kwargs::Validate("Test-v0", {}, {{"x", 1}}, ArgumentKind::kResetOption).message()),
      HasSubstr("Test-v0: unknown reset option 'x'; Test-v0 takes no reset options"));
  EXPECT_THAT(std::string(Kwargs::Parse("Test-v0", {}, {{"x", 1}}).status().message()),
              HasSubstr("Test-v0: unknown kwarg 'x'; Test-v0 takes no kwargs"));
}

TEST(KwargsTest, WithDefaultsReadsValidatedValuesAsParseDoes) {
  const Struct given = {{"size", 7}, {"reward", Value()}, {"probs", List{0.5, 0.5}}};
  const Kwargs kwargs = Kwargs::WithDefaults(Specs(), given);
  const absl::StatusOr<Kwargs> parsed = Kwargs::Parse("Test-v0", Specs(), given);
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(kwargs.values(), parsed->values());
  EXPECT_EQ(kwargs.GetInt("size"), 7);
  EXPECT_TRUE(kwargs.WasGiven("size"));
  EXPECT_EQ(kwargs.GetDouble("reward"), -1.0);
  EXPECT_FALSE(kwargs.WasGiven("reward"));
  EXPECT_EQ(kwargs.GetDoubleList("probs"), (std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(kwargs.GetString("preset"), "a");
  // Keys the specs do not declare are left out.
  EXPECT_EQ(Kwargs::WithDefaults(Specs(), {{"other", 1}}).values().count("other"), 0u);
}

}  // namespace
}  // namespace gymrpc::envs
