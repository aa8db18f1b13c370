// Process-wide settings every roboemu binary applies first thing in main.
#ifndef ROBOEMU_CORE_BASE_PROCESS_TUNING_H_
#define ROBOEMU_CORE_BASE_PROCESS_TUNING_H_

namespace roboemu {

// - Turns off Abseil's deadlock graph. Debian's Abseil is built without
//   NDEBUG, which leaves the graph on and makes every Mutex lock several
//   times dearer (255 against 61 ns for a nested pair). The tests keep it.
// - Keeps freed heap memory for reuse: blocks up to 32 MiB come from the
//   heap rather than mmap, and up to 64 MiB of free heap stay mapped.
//   glibc's defaults map and unmap each block above 128 KiB (a 1000-row
//   answer is 272 KB), so every query paid fresh page faults: 1000 rows of
//   3-40-34 took 1.0 ms in core instead of 0.6 ms.
void TuneProcess();

}  // namespace roboemu

#endif  // ROBOEMU_CORE_BASE_PROCESS_TUNING_H_
