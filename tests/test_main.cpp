// Catch2's main for the unit tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include "use_shipped.hpp"

// The scenarios run as under the kbc program: the shipped compiled rules, plant type 'mujoco' where built.
static const bool shipped_in_use = (kbc::use_shipped_rules_and_plants(), true);
