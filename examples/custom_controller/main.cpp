// A cohort command line that knows one more law: distance_formation. Everything else -- run,
// sweep, bench, validate, list, laws, plot, and world/agent/launch with DDS -- is cohort's.
#include <cohort/cli.hpp>

#include "distance_formation.hpp"

int main(int argc, char** argv) {
  // Registered inside the command line's guard: a law it refuses is an error line, not an abort.
  return cohort::cli::main(argc, argv, {custom_controller::distance_formation_law()});
}
