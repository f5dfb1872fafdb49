// qavatar transfer: target-domain training (e.g. the UR5e) with any method of rl/method.hpp —
// QAvatar with a frozen Panda source critic, its ablations, fine-tuning or SAC from scratch — on
// the same trainer as `qavatar train` (evaluation, best model, progress.csv, checkpoints,
// --resume). α, ε_td, ε_cd and the mapping loss go into progress.csv and the progress line.
#include "training_verb.hpp"

int main(int argc, char** argv) {
  return qavatar_bringup::run_training_verb(
      {"transfer", "ur5e", true,
       "--config F --source DIR [--method M] [--steps N] [--seed S] [--out DIR] [--resume]"},
      argc, argv);
}
