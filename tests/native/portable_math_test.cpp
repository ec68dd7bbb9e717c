// sin, cos and log in plain arithmetic (core/geometry/portable_math.h): close to the C
// library's, so samples keep their shape, while the same bits come out natively and in wasm.
#include "core/geometry/portable_math.h"

#include <gtest/gtest.h>

#include <cmath>

namespace polylab {
namespace {

TEST(PortableMath, SinCosAndLogAgreeWithTheCLibraryToAFewUlps) {
  for (int i = -200000; i <= 200000; ++i) {
    const double x = i * 1.3e-3;  // about +-260, many turns
    ASSERT_NEAR(portable_sin(x), std::sin(x), 4e-16) << x;
    ASSERT_NEAR(portable_cos(x), std::cos(x), 4e-16) << x;
    const double y = std::exp(i * 3e-3);  // e^-600 .. e^600
    ASSERT_NEAR(portable_log(y), std::log(y), 4e-16 * std::max(1.0, std::abs(std::log(y)))) << y;
  }
  EXPECT_EQ(portable_log(1.0), 0.0);
  EXPECT_EQ(portable_sin(0.0), 0.0);
  EXPECT_EQ(portable_cos(0.0), 1.0);
  EXPECT_TRUE(std::isnan(portable_log(-1.0)));
  EXPECT_EQ(portable_log(0.0), -INFINITY);
}

}  // namespace
}  // namespace polylab
