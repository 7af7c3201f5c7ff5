// cohort: run, check and inspect multi-agent formation-containment scenarios. The whole command
// line is the library's (cohort/cli.hpp); only the built-in laws are registered.
#include <cohort/cli.hpp>

int main(int argc, char** argv) { return cohort::cli::main(argc, argv); }
