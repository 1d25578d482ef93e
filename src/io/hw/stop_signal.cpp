#include "pneumarm/io/hw/stop_signal.hpp"

namespace pneumarm::io {

StopSignalScope::StopSignalScope() = default;

StopSignalScope::~StopSignalScope() = default;

int StopSignalScope::received() noexcept { return config::ReceivedStopSignal(); }

}  // namespace pneumarm::io
