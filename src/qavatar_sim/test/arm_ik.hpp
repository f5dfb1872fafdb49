#pragma once

// Test-only kinematic inverse kinematics for the scripted door opening: damped least squares on
// the grip site's pose in a scratch mjData (the env's own state is never touched), joint limits
// enforced by clamping, restarts from deterministic seeds. The script turns its answers into
// joint-velocity actions; nothing here applies a force.
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "qavatar_sim/tasks/sim_env.hpp"

namespace door_test {

struct GripPose {
  Eigen::Vector3d p;
  Eigen::Matrix3d r;  // columns: the hand's x, y, z axes in the world
};

class ArmIk {
 public:
  explicit ArmIk(const qavatar_sim::SimEnv& env)
      : m_(env.model()), s_(mj_makeData(env.model())), arm_(env.arm()) {
    const size_t n = arm_.dof();
    lo_.resize(n);
    hi_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      for (int j = 0; j < m_->njnt; ++j) {
        if (m_->jnt_qposadr[j] == arm_.qpos_address()[i]) {
          lo_[i] = m_->jnt_range[2 * j];
          hi_[i] = m_->jnt_range[2 * j + 1];
        }
      }
    }
  }
  ~ArmIk() { mj_deleteData(s_); }
  ArmIk(const ArmIk&) = delete;
  ArmIk& operator=(const ArmIk&) = delete;

  // Copies the whole state (arm, gripper, door) from `d`.
  void load(const mjData* d) {
    mju_copy(s_->qpos, d->qpos, m_->nq);
    update();
  }
  mjData* scratch() { return s_; }
  void update() {
    mj_kinematics(m_, s_);
    mj_comPos(m_, s_);
  }
  Eigen::VectorXd q() const {
    Eigen::VectorXd v(arm_.dof());
    for (size_t i = 0; i < arm_.dof(); ++i) v[i] = s_->qpos[arm_.qpos_address()[i]];
    return v;
  }
  void set_q(const Eigen::VectorXd& v) {
    for (size_t i = 0; i < arm_.dof(); ++i) s_->qpos[arm_.qpos_address()[i]] = v[i];
    update();
  }
  GripPose grip() const {
    const int s = arm_.eef_site();
    GripPose g;
    g.p = Eigen::Map<const Eigen::Vector3d>(s_->site_xpos + 3 * s);
    g.r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s_->site_xmat + 9 * s);
    return g;
  }
  double position_error(const GripPose& t) const { return (t.p - grip().p).norm(); }
  double rotation_error(const GripPose& t) const {
    return Eigen::AngleAxisd(t.r * grip().r.transpose()).angle();
  }
  // Damped least squares toward `t` from the scratch state's joints, kept 0.01 rad inside the
  // limits (the arm works close to them below the handle).
  void solve(const GripPose& t, int iterations) {
    const size_t n = arm_.dof();
    std::vector<double> jp(3 * m_->nv), jr(3 * m_->nv);
    for (int it = 0; it < iterations; ++it) {
      const GripPose g = grip();
      Eigen::Matrix<double, 6, 1> e;
      e.head<3>() = t.p - g.p;
      const Eigen::AngleAxisd aa(t.r * g.r.transpose());
      e.tail<3>() = aa.angle() * aa.axis();
      if (e.head<3>().norm() < 1e-4 && e.tail<3>().norm() < 1e-3) return;
      mj_jacSite(m_, s_, jp.data(), jr.data(), arm_.eef_site());
      Eigen::MatrixXd j(6, n);
      for (size_t c = 0; c < n; ++c) {
        for (int r = 0; r < 3; ++r) {
          j(r, c) = jp[r * m_->nv + arm_.dof_address()[c]];
          j(3 + r, c) = jr[r * m_->nv + arm_.dof_address()[c]];
        }
      }
      const Eigen::MatrixXd jjt = j * j.transpose() + 1e-4 * Eigen::MatrixXd::Identity(6, 6);
      Eigen::VectorXd dq = j.transpose() * jjt.ldlt().solve(e);
      if (dq.norm() > 0.3) dq *= 0.3 / dq.norm();
      Eigen::VectorXd qq = q() + dq;
      for (size_t i = 0; i < n; ++i) qq[i] = std::clamp(qq[i], lo_[i] + 0.01, hi_[i] - 0.01);
      set_q(qq);
    }
  }
  // Robot-vs-object contacts deeper than 2 mm in the scratch state.
  bool collides() {
    mj_collision(m_, s_);
    for (int i = 0; i < s_->ncon; ++i) {
      const mjContact& c = s_->contact[i];
      const bool r1 = m_->geom_contype[c.geom1] == 2, r2 = m_->geom_contype[c.geom2] == 2;
      if (r1 != r2 && c.dist < -0.002) return true;
    }
    return false;
  }
  // Seed k: k = 0 the scratch state's joints, else uniform inside the limits (0.1 rad in),
  // from mt19937's specified output so that every standard library draws the same seeds.
  Eigen::VectorXd seed(int k, const Eigen::VectorXd& current) const {
    if (k == 0) return current;
    std::mt19937 rng(static_cast<uint32_t>(k));
    Eigen::VectorXd v(arm_.dof());
    for (size_t i = 0; i < arm_.dof(); ++i) {
      const double u = static_cast<double>(rng()) / 4294967296.0;
      v[i] = lo_[i] + 0.1 + u * (hi_[i] - lo_[i] - 0.2);
    }
    return v;
  }

 private:
  const mjModel* m_;
  mjData* s_;
  const qavatar_sim::MujocoArm& arm_;
  Eigen::VectorXd lo_, hi_;
};

}  // namespace door_test
