// Which class is rest: the simulator's, the paper's and the Myo Armband Dataset's names, in any case.
#include "midhmi/core/rest_class.hpp"

#include <gtest/gtest.h>

namespace midhmi {
namespace {

TEST(RestClass, TheNamesOfRestInAnyCase) {
  for (const char* name : {"Re", "re", "REST", "rest", "Neutral", "neutral"}) EXPECT_TRUE(is_rest_class(name)) << name;
  for (const char* name : {"", "R", "CG", "Hand Close", "restful", "neutra", "Wrist Flexion"}) EXPECT_FALSE(is_rest_class(name)) << name;
}

}  // namespace
}  // namespace midhmi
