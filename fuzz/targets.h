#pragma once
// Fuzz targets for every parser of outside data (issue 20). Each takes the raw
// bytes of one input, writes them where the parser expects a file, and runs
// the parser. A parser may accept the input or throw InputError (the
// documented failure); any other exception, a crash or a sanitizer report is a
// bug. Shared by the libFuzzer binaries (fuzz/entry.cpp) and the ctest that
// replays the seed corpora and the regressions (tests/fuzz/corpus_test.cpp).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hippo::fuzz {

using Target = int (*)(const uint8_t* data, size_t size);

int Ply(const uint8_t* data, size_t size);         // PLY mesh and point cloud, BOP texture
int Obj(const uint8_t* data, size_t size);         // OBJ, then "\n@@MTL@@\n", then its MTL
int BopJson(const uint8_t* data, size_t size);     // byte 0 picks the file, the rest is JSON
int ResultsCsv(const uint8_t* data, size_t size);  // BOP results CSV
int ImageFile(const uint8_t* data, size_t size);   // byte 0 picks colour/depth/mask, rest PNG/JPEG
int PriorOutput(const uint8_t* data,
                size_t size);  // prior.ply @@FILE@@ first_view.ply @@FILE@@ meta.json

struct NamedTarget {
  const char* name;  // also the folder under fuzz/corpus/ and fuzz/regressions/
  Target run;
};
const std::vector<NamedTarget>& AllTargets();

// How many parses of the inputs run since the last reset ended in acceptance
// and in InputError: the corpus test checks that every seed is accepted by
// at least one parser (a seed that is rejected reaches no deep code).
struct Outcome {
  int accepted = 0, rejected = 0;
};
Outcome TakeOutcome();  // returns the counts and resets them

}  // namespace hippo::fuzz
