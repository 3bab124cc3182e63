// hippo: model-free 6D object pose estimation and tracking from RGB-D video.
// Exit codes: 0 success, 1 internal error, 2 bad input or options, 3 ran
// but produced no result (the printed status says why), 4 `track` ran but
// lost the object for some frames.
#include <csignal>
#include <iostream>

#include "commands.h"
#include "hippo/util/error.h"
#include "hippo/util/process.h"

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) would otherwise kill the process with SIGXFSZ
  // mid-write; ignored, the write fails with EFBIG and the writer reports the
  // file (exit 2) and removes its partial output, as for a full disk.
  std::signal(SIGXFSZ, SIG_IGN);
  hippo::KeepFreedMemoryForReuse();
  CLI::App app{"hippo: model-free, zero-shot 6D object pose estimation and tracking (HIPPo)"};
  app.require_subcommand(1);
  hippo::cli::AddDemo(app);
  hippo::cli::AddSynth(app);
  hippo::cli::AddEval(app);
  hippo::cli::AddBench(app);
  hippo::cli::AddDream(app);
  hippo::cli::AddStandinPrior(app);
  hippo::cli::AddTrackOnly(app);
  hippo::cli::AddTrack(app);
  hippo::cli::AddConvert(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const hippo::cli::ExitCode& e) {
    return e.code;
  } catch (const hippo::InputError& e) {
    std::cerr << "hippo: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hippo: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
