#pragma once
// Streams the sweeps of a flight recording's scans.bin (format in
// docs/flight-recording.md) one at a time: the framework's reader, which
// read_scans() and the replay plugin use too, under the name the offline
// tools have used.
#include "kestrel/recorder.hpp"

namespace kestrel::scanio {

using RecordingScanReader = kestrel::ScanRecordReader;

}  // namespace kestrel::scanio
