// The parts of LibTorch's C++ API that qavatar_core uses (tensors and autograd, modules and
// Linear, Adam, archives) instead of all of <torch/torch.h>: measured here, 9 s to parse instead
// of 12, and its precompiled header loads in 2.9 s instead of 5.2 per translation unit.
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/linear.h>
#include <torch/optim/adam.h>
#include <torch/serialize.h>
