// This process's resident memory from /proc/self/status, in MiB: VmRSS (now) and VmHWM (its peak
// since exec). RSS counts touched pages only, so these are what the budget is about. Reads a file:
// for start-up checkpoints and the end of a run, never inside the cycle.
#pragma once

namespace lagr::app {

struct ProcessMemory {
  double rss_mib = -1;   // VmRSS; -1 when /proc is not there
  double peak_mib = -1;  // VmHWM
};

ProcessMemory process_memory();

}  // namespace lagr::app
