// qavatar train: SAC on one task/robot pair in-process, with evaluation, best model,
// progress.csv, periodic checkpoints and --resume.
#include "training_verb.hpp"

int main(int argc, char** argv) {
  return qavatar_bringup::run_training_verb(
      {"train", "panda", false,
       "--config F [--config F2 ...] [--steps N] [--seed S] [--out DIR] [--resume]"},
      argc, argv);
}
