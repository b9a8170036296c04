// Catch2's main, shared by the tests of every layer.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
