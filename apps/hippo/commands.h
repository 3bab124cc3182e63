#pragma once
// The hippo CLI is a table of subcommands, each a thin layer that fills a
// library options struct, calls the library and prints JSON.
#include <CLI/CLI.hpp>

namespace hippo::cli {

void AddDemo(CLI::App& app);
void AddSynth(CLI::App& app);
void AddEval(CLI::App& app);
void AddBench(CLI::App& app);
void AddDream(CLI::App& app);
void AddStandinPrior(CLI::App& app);
void AddTrackOnly(CLI::App& app);
void AddBenchUpdate(CLI::App* bench);  // `bench update`, `bench recon`
void AddTrack(CLI::App& app);


// Thrown by a subcommand to end with a given exit code after printing its
// own result (e.g. 3: ran, but produced no result; the status says why).
struct ExitCode {
  int code;
};

}  // namespace hippo::cli
