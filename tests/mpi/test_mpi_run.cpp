#include <gtest/gtest.h>
TEST(MpiPlaceholder, Builds) {}
