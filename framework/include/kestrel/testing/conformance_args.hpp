#pragma once
// The command-line options both front ends of the conformance suite take
// (kestrel-conformance and `kestrel plugins --check`).
#include <string>
#include <vector>

#include "kestrel/testing/conformance.hpp"

namespace kestrel::testing {

/// Takes --plugin NAME, --slot, --path (repeatable), --param KEY=YAML
/// (repeatable), --world, --real-lidar and --quick out of `args`; leaves
/// the rest. Throws
/// std::invalid_argument for an option without its value or a --param
/// without '='.
ConformanceTarget parse_conformance_args(std::vector<std::string>& args, bool* quick);

}  // namespace kestrel::testing
