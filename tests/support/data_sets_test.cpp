// The rule for data sets the tests read from ../shared: in CI (CI=true) a missing one fails,
// elsewhere the test skips with a message.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "support/test_support.hpp"

namespace foresight {
namespace {

/// Sets CI to `value` (unset for nullopt) for its lifetime.
class CiVariable {
 public:
  explicit CiVariable(const std::optional<std::string>& value) {
    if (const char* old = std::getenv("CI")) old_ = old;
    if (value)
      setenv("CI", value->c_str(), 1);
    else
      unsetenv("CI");
  }
  ~CiVariable() {
    if (old_)
      setenv("CI", old_->c_str(), 1);
    else
      unsetenv("CI");
  }
  CiVariable(const CiVariable&) = delete;
  CiVariable& operator=(const CiVariable&) = delete;

 private:
  std::optional<std::string> old_;
};

TEST(DataSets, AMissingOneFailsInCi) {
  const CiVariable ci("true");
  EXPECT_TRUE(test::in_ci());
  EXPECT_NONFATAL_FAILURE(EXPECT_FALSE(test::data_present("", "../shared/data/x.csv")),
                          "../shared/data/x.csv is absent");
  EXPECT_TRUE(test::data_present(test::repo_path("data/sample/ir_sweep.csv"), "the sweep"));
}

TEST(DataSets, AMissingOneIsNoFailureOutsideCi) {
  for (const std::optional<std::string> value : {std::optional<std::string>(), {"false"}, {"1"}}) {
    const CiVariable ci(value);
    EXPECT_FALSE(test::in_ci());
    EXPECT_FALSE(test::data_present("", "../shared/data/x.csv"));  // and no failure
  }
}

}  // namespace
}  // namespace foresight
