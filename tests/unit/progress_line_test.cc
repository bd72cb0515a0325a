// The progress line: what it shows, and the latest and best evaluation once there is one.
#include "rl/train/progress_line.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace gymrpc::train {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// What `line` wrote to its file so far.
std::string Written(std::FILE* file) {
  std::fflush(file);
  std::rewind(file);
  std::string text;
  for (int c = std::fgetc(file); c != EOF; c = std::fgetc(file))
    text.push_back(static_cast<char>(c));
  return text;
}

TEST(ProgressLineTest, ShowsTheLatestAndTheBestEvaluationOnceThereIsOne) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  {
    ProgressLine line(true, file);
    line.Update(3, 120, 40.5, {{"epsilon", 0.5}}, /*force=*/true);
    const std::string before = Written(file);
    EXPECT_THAT(before, HasSubstr("episode 3  steps 120  mean return(100) 40.50  epsilon 0.5"));
    EXPECT_THAT(before, Not(HasSubstr("eval")));
    line.ShowEvaluations(91.25, 500.0);
    line.Update(4, 160, 41.0, {{"epsilon", 0.4}}, /*force=*/true);
    EXPECT_THAT(Written(file), HasSubstr("episode 4  steps 160  mean return(100) 41.00  epsilon "
                                         "0.4  eval 91.25 (best 500.00)"));
  }
  std::fclose(file);
}

TEST(ProgressLineTest, WritesNothingWhenDisabled) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  {
    ProgressLine line(false, file);
    line.ShowEvaluations(1.0, 2.0);
    line.Update(1, 10, 1.0, {}, /*force=*/true);
  }
  EXPECT_EQ(Written(file), "");
  std::fclose(file);
}

}  // namespace
}  // namespace gymrpc::train
