// A cohort command line that knows one more law: distance_formation. Everything else -- run,
// sweep, bench, validate, list, laws, plot, and world/agent/launch with DDS -- is cohort's.
#include <cohort/cli.hpp>

#include "distance_formation.hpp"

int main(int argc, char** argv) {
  cohort::register_law(custom_controller::distance_formation_law());
  return cohort::cli::main(argc, argv);
}
