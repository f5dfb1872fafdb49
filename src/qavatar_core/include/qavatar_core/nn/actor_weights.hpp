#pragma once

// A trained actor as plain arrays, for the policy node's Eigen MLP and the PolicyWeights
// message. No LibTorch.
#include <cstdint>
#include <vector>

namespace qavatar_core {

struct DenseLayer {
  int64_t in = 0;
  int64_t out = 0;
  std::vector<float> weight;  // [out, in] row-major (torch.nn.Linear convention)
  std::vector<float> bias;    // [out]
};

// y = L_n(relu(... relu(L_0(obs)))); y[0:act_dim] is the mean and y[act_dim:2 act_dim] the
// log-std (clamp to [-20, 2]) of the pre-tanh Gaussian; the deterministic action is
// tanh(mean).
struct ActorWeights {
  int64_t obs_dim = 0;
  int64_t act_dim = 0;
  std::vector<DenseLayer> layers;
};

}  // namespace qavatar_core
