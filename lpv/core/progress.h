// Progress of long computations (issue 24 item 5): a search, a rate
// bracket, a falsification or a campaign can run for minutes, and says what
// it is doing through a sink the caller provides (the CLI writes the lines to
// standard error unless --quiet; standard output stays the report or its
// JSON). An empty sink is silent. Sinks are called from the computation's
// own thread; a campaign's workers call theirs under a lock.
#ifndef LPV_CORE_PROGRESS_H_
#define LPV_CORE_PROGRESS_H_

#include <functional>
#include <string>

namespace lpv {

/// Receives one line at a time (no newline).
using ProgressSink = std::function<void(const std::string& line)>;

}  // namespace lpv

#endif  // LPV_CORE_PROGRESS_H_
