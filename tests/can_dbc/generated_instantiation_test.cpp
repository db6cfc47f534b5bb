// Every generated member template of every test codec, instantiated under GCC and mu_warnings
// (clang++ and arm-none-eabi-g++ compile the same through generated_compile_check.cpp).

#include <gtest/gtest.h>

#include "codec_exercise.hpp"

TEST(DbcGenerated, EveryMemberTemplateInstantiates) {
  EXPECT_GT(mu::dbc_test::exercise_all_generated_codecs(), 0);
}
