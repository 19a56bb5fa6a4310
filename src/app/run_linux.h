// `lagr run --platform linux --config FILE [--course LABEL] [--long-range on|off]
//          [--long-range-hz HZ] [--seed N] [--max-time-s S]
//          [--log DIR [--log-jpeg-quality Q] [--log-sync none|periodic|record]]`
// --log records the run for `lagr replay` (run_log.h): DIR/lagr.log, the loop's inputs (the
// socket or V4L2 heads' JPEG bytes as received, the vehicle io's batches, the clock), commands,
// its threaded long-range schedule and map hashes; DIR/devices.log, the GPS/IMU bytes and CAN
// frames the device thread read and wrote.
// The driving loop on the devices the configuration names (linux_platform.h), paced at 10 Hz on
// CLOCK_MONOTONIC. It knows no truth: time is the platform clock's, distance the wheels' (the
// odometry frame's path), interventions the carries the loop detected (the robot moved without
// its wheels). It prints a progress line every 10 s, `latency:` (camera exposure -> decoded
// pair, socket cameras) and ends with the simulated run's line:
//   result: course=LABEL long_range=on|off goal=reached|failed time_s=T distance_m=D interventions=N
// SIGINT / SIGTERM end the run (zero command first). Exit status 0 when the goal was reached.
#pragma once

#include "app/args.h"

namespace lagr::app {

int run_on_linux(const Args& args);

}  // namespace lagr::app
