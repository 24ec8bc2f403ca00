// GPU test runner: GoogleTest plus texel's own --update-goldens switch.
#include <gtest/gtest.h>

#include <cstring>

#include "gpu/golden.hpp"

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--update-goldens") == 0) {
            texel::test::set_update_goldens(true);
        }
    }
    return RUN_ALL_TESTS();
}
