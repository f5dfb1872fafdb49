#pragma once

// A shipped source directory's manifest.yaml, read and written here only: what the source was
// trained on (task, robot, task version, sizes), its SAC checkpoint, and the fitted flow sets
// `qavatar fit-flow` adds under `flows:`. No LibTorch, no yaml-cpp in this header.
#include <cstdint>
#include <string>

#include "qavatar_core/env.hpp"

namespace qavatar_core {

struct SourceManifest {
  std::string dir;
  std::string manifest_path;
  std::string task;
  std::string robot;
  int task_version = 0;
  int64_t obs_dim = 0;
  int64_t act_dim = 0;
  std::string checkpoint;  // path
};

// ConfigError naming the file and the field when the manifest is missing, unreadable or lacks
// a field, or its dims or task version disagree with the checkpoint's own manifest.
SourceManifest read_source_manifest(const std::string& dir);

// ConfigError unless the source fits `spec`, its own task as this build defines it (sizes,
// task version); the error names the manifest.
void require_source_fits(const SourceManifest& m, const EnvSpec& spec);

// The files of one fitted flow set (`flows.<set>`): separate state and action flows, or one
// joint (s, a) flow. Paths are the source directory's.
struct FlowSetFiles {
  bool joint = false;
  std::string state, action;  // separate
  std::string joint_file;     // joint
};
// ConfigError naming the set, the manifest and the fit-flow command that makes it when the set
// is absent, its kind is unknown or a file it names does not exist.
FlowSetFiles read_flow_set(const SourceManifest& m, const std::string& set);

}  // namespace qavatar_core
