#pragma once

// Owning handles for MuJoCo's C objects.
#include <mujoco/mujoco.h>

#include <memory>

namespace qavatar_sim {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

}  // namespace qavatar_sim
