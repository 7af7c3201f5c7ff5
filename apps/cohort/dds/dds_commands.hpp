#pragma once
// The distributed subcommands (world, agent, launch): built when CycloneDDS is found.

#include <CLI/CLI.hpp>

namespace cohort::cli {

struct DdsCommands;

// Adds `world`, `agent` and `launch` to the app; returns what dispatch() needs.
DdsCommands* add_dds_commands(CLI::App& app);
// Runs the one that was given; -1 when none of them was.
int dispatch_dds(CLI::App& app, DdsCommands* commands, const char* argv0);

}  // namespace cohort::cli
