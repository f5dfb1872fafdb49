#pragma once

// Builds a MuJoCo model from the MJCF files in models/: a scene template (door_scene.xml,
// wipe_scene.xml) whose <include file="..."/> elements and ${name} variables
// are expanded here, so one arm file serves every scene and end effector. Included files are
// whole MJCF documents; their <mujoco> root is dropped and their children are inserted where
// the include stood (MuJoCo's own include semantics, plus variables). Comments are removed
// before expansion.
#include <map>
#include <string>

#include "qavatar_sim/mujoco_handles.hpp"

namespace qavatar_sim {

// The installed models directory (share/qavatar_sim/models), or $QAVATAR_SIM_MODELS when set.
std::string default_models_dir();

// Expands `file` (relative to `models_dir`) to one self-contained MJCF text.
// Throws qavatar_msgs::ConfigError naming the file for a missing file, an unknown ${variable},
// an unterminated comment or tag, or includes nested deeper than 8.
std::string expand_scene(const std::string& models_dir, const std::string& file,
                         const std::map<std::string, std::string>& variables);

// expand_scene + mj_loadXML. Throws ConfigError with MuJoCo's message for invalid MJCF.
ModelPtr load_scene(const std::string& models_dir, const std::string& file,
                    const std::map<std::string, std::string>& variables);

}  // namespace qavatar_sim
