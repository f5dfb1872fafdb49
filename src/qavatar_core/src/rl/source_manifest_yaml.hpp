#pragma once

// The yaml-cpp side of rl/source_manifest.hpp, for the code in core that writes a flow set.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>

#include "qavatar_core/rl/source_manifest.hpp"

namespace qavatar_core {

// Rewrites manifest.yaml keeping everything before its `flows:` block (kept last) as it was and
// every other flow set; `emit` writes the new value of flows.<set> given its old one (null when
// there was none). Atomic; the caller holds the directory's lock when processes may race.
void rewrite_flow_set(const SourceManifest& m, const std::string& set,
                      const std::function<void(YAML::Emitter&, const YAML::Node& old)>& emit);

}  // namespace qavatar_core
