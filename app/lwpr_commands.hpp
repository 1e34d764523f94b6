// `alm lwpr ...`: train and evaluate LWPR on logged data, generate demo streams, run the demo.
#pragma once

#include <string>
#include <vector>

namespace alm::app {

struct FitOptions {
  std::string train, test;
  int inputs = 0, outputs = 0;
  std::vector<std::string> sets;  ///< key=value learner parameters
  int epochs = 1;
  std::string save, load;
  std::string predictions;  ///< CSV of the test set's predictions and bounds
};

/// Trains on TRAIN in order, evaluates on TEST, prints one JSON object. Returns the exit code.
int lwpr_fit(const FitOptions& o);

struct DemoOptions {
  long rows = 20000;
  unsigned long seed = 1;
  long every = 2000;
};

/// Learns the cross function online, printing progress and the final test error.
int lwpr_demo(const DemoOptions& o);

struct StreamOptions {
  std::string name;
  long rows = 20000;
  unsigned long seed = 1;
  bool test = false;
  bool held_out = false;  ///< noisy held-out samples instead (for calibration)
  std::string out;        ///< empty: standard output
};

/// Writes a stream of alm/lwpr_streams.hpp as CSV.
int lwpr_stream(const StreamOptions& o);

}  // namespace alm::app
