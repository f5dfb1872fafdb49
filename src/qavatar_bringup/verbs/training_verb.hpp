#pragma once

// `qavatar train` and `qavatar transfer`: one program around a TrainingRun, which the two verbs
// configure (their parameter section, default robot, flags and usage line).
#include <string>

namespace qavatar_bringup {

struct TrainingVerb {
  std::string name;           // "train": also the params files' section
  std::string default_robot;  // "panda"
  bool with_method = false;   // --source, --method and the qavatar.* section
  std::string usage;          // after "usage: qavatar <name> "
};

int run_training_verb(const TrainingVerb& verb, int argc, char** argv);

}  // namespace qavatar_bringup
