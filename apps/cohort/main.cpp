// cohort: run, check and inspect multi-agent formation-containment scenarios.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cohort: distributed formation-containment control of robot swarms"};
  app.require_subcommand(1);

  app.add_subcommand("list", "List the built-in scenarios");

  auto* validate =
      app.add_subcommand("validate", "Check a scenario and print its agents and graph");
  std::string validate_scenario;
  std::vector<std::string> validate_sets;
  validate->add_option("scenario", validate_scenario, "YAML file or built-in scenario name")
      ->required();
  validate->add_option("--set", validate_sets, "Override a value: KEY=VALUE (dotted path)");

  auto* run = app.add_subcommand("run", "Run a scenario and write its results");
  cohort::cli::RunOptions options;
  run->add_option("scenario", options.scenario, "YAML file or built-in scenario name")
      ->capture_default_str();
  run->add_option("--out", options.out_dir, "Output folder (default out/<scenario name>)");
  run->add_option("--set", options.overrides, "Override a value: KEY=VALUE (dotted path)");
  run->add_flag("--check", options.check, "Exit 1 unless every expectation of `expect:` holds");
  run->add_flag("--quiet", options.quiet, "Print nothing but errors");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // usage error
  }

  if (app.got_subcommand("list")) return cohort::cli::list_scenarios();
  if (app.got_subcommand("validate")) {
    return cohort::cli::validate_scenario(validate_scenario, validate_sets);
  }
  return cohort::cli::run_scenario(options);
}
