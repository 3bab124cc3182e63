#pragma once
// The hippo CLI is a table of subcommands, each a thin layer that fills a
// library options struct, calls the library and prints JSON.
#include <CLI/CLI.hpp>

namespace hippo::cli {

void AddDemo(CLI::App& app);
void AddSynth(CLI::App& app);
void AddEval(CLI::App& app);
void AddBench(CLI::App& app);

}  // namespace hippo::cli
