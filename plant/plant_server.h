#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/bus_params.h"

#include "plant/plant.h"

namespace hbf {

struct PlantServerOptions {
  BusParams bus;              // the run's bus: URL, run key, receive buffer
  bool serve_one_run = true;  // exit after the first run's stop
  // A bound run whose sim (HBF_RUN) is silent for this long is over.
  double sim_timeout_s = 10;
  // Real time: SCHED_FIFO for the tick loop where permitted.
  bool realtime_priority = true;
  std::string log_prefix = "[plant]";
};

/// Serves `plant` over LCM by the plant protocol (docs/plants.md): it
/// announces the plant's spec once a second (its heartbeat), binds to the
/// run that first commands it, answers resets and acts (lockstep; a
/// repeated command gets the same answer again, never a second step) or
/// ticks at the commanded period, applying the act that answers its newest
/// state or holding the previous action (real time). Commands that are
/// malformed (wrong width, NaN, out of bounds, unknown kind) are counted
/// and refused, never applied.
class PlantServer {
 public:
  PlantServer(Plant* plant, PlantServerOptions options);
  ~PlantServer();

  /// Serves until the run ends (serve_one_run), a stop signal, or the
  /// run's sim is lost. Returns the exit code: 0 after a run's stop, 1 when
  /// its sim was lost, 3 on a stop signal. Throws std::invalid_argument for
  /// a plant whose description is not a valid spec, std::runtime_error when
  /// LCM cannot start.
  int Run();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hbf
