#include "app/process_memory.h"

#include <cstdio>
#include <cstring>

namespace lagr::app {

ProcessMemory process_memory() {
  ProcessMemory m;
  FILE* f = fopen("/proc/self/status", "r");
  if (f == nullptr) return m;
  char line[256];
  while (fgets(line, sizeof line, f) != nullptr) {
    long kib = 0;
    if (sscanf(line, "VmRSS: %ld kB", &kib) == 1) m.rss_mib = kib / 1024.0;
    if (sscanf(line, "VmHWM: %ld kB", &kib) == 1) m.peak_mib = kib / 1024.0;
  }
  fclose(f);
  return m;
}

}  // namespace lagr::app
