// The tests' main: the built-in controllers are registered first, as every
// program that reads scenarios does (runner/controllers/built_in_controllers.h).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "nmpc_sim/runner/controllers/built_in_controllers.h"

int main(int argc, char** argv) {
  nmpc::RegisterBuiltInControllers();
  return Catch::Session().run(argc, argv);
}
