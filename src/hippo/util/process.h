#pragma once
// What this process holds right now (Linux /proc): the soak bench reads these
// per frame to show that a long run holds memory, files and threads flat.

namespace hippo {

double PeakRssMiB();     // peak resident set size so far [MiB]
double CurrentRssMiB();  // resident set size now [MiB]; 0 where /proc is absent
int OpenFileCount();     // open file descriptors; -1 where /proc is absent
int ThreadCount();       // threads of this process; -1 where /proc is absent

}  // namespace hippo
