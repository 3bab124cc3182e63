#pragma once
// What this process holds right now (Linux /proc): the soak bench reads these
// per frame to show that a long run holds memory, files and threads flat.

namespace hippo {

double PeakRssMiB();     // peak resident set size so far [MiB]
double CurrentRssMiB();  // resident set size now [MiB]; 0 where /proc is absent
int OpenFileCount();     // open file descriptors; -1 where /proc is absent
int ThreadCount();       // threads of this process; -1 where /proc is absent

// Makes glibc keep freed blocks up to 32 MiB for reuse instead of returning
// them to the kernel (malloc's mmap and trim thresholds). A mesh update's
// grids (≈ 10 MB each) are then fresh pages no more: on these VMs their
// page faults were half the update's time (bench update, fuse, 30k points:
// 276 → 125 ms). A process keeps up to 512 MiB of freed memory. Called by
// the CLI; an embedding program chooses for itself.
void KeepFreedMemoryForReuse();

}  // namespace hippo
