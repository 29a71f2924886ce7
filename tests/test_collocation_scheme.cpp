#include <gtest/gtest.h>
#include "transcriptions/collocation_scheme.h"
TEST(Scheme, Builds) { auto s = lobatto::gauss_lobatto7_scheme(); EXPECT_EQ(s.points(), 7); }
