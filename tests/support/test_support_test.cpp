// Tests of tests/test_support.h's rule for missing test data: skipped with a
// warning locally, a failure under CI=true.
#include <cstdlib>
#include <string>

#include <catch2/catch.hpp>

#include "test_support.h"

namespace {

// Sets CI to `value` (nullptr: unset) for the guard's lifetime.
class CiAs {
 public:
  explicit CiAs(const char* value) {
    const char* old = std::getenv("CI");
    had_ = old != nullptr;
    if (had_) old_ = old;
    if (value)
      ::setenv("CI", value, 1);
    else
      ::unsetenv("CI");
  }
  ~CiAs() {
    if (had_)
      ::setenv("CI", old_.c_str(), 1);
    else
      ::unsetenv("CI");
  }

 private:
  bool had_ = false;
  std::string old_;
};

const std::string kMissing = "/nonexistent/pfc-test-data/none.off";

}  // namespace

TEST_CASE("test support: missing data is skipped (false) outside CI", "[support]") {
  CHECK(pfc_test::data_path("tosca/cat0.off") == std::string(PFC_DATA_DIR) + "/tosca/cat0.off");
  for (const char* ci : {static_cast<const char*>(nullptr), "false", ""}) {
    CiAs as(ci);
    CHECK_FALSE(pfc_test::data_required());
    CHECK_FALSE(pfc_test::data_available(kMissing));
    CHECK_FALSE(pfc_test::data_available({std::string(PFC_SOURCE_DIR) + "/CMakeLists.txt", kMissing}));
  }
  CHECK(pfc_test::data_available(std::string(PFC_SOURCE_DIR) + "/CMakeLists.txt"));
}

// data_available FAILs (CI needs the data), which [!shouldfail] turns into a pass;
// had it returned false quietly, this test would fail.
TEST_CASE("test support: missing data fails the test under CI=true", "[support][!shouldfail]") {
  CiAs as("true");
  CHECK(pfc_test::data_required());
  pfc_test::data_available(kMissing);
}
