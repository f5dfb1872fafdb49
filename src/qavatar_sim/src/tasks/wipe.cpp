#include "qavatar_sim/tasks/wipe.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "qavatar_msgs/errors.hpp"

namespace qavatar_sim {
namespace {

std::vector<std::string> wipe_object_names() {
  return {"proportion_wiped",
          "wipe_radius",
          "wipe_centroid_x",
          "wipe_centroid_y",
          "wipe_centroid_z",
          "gripper_to_wipe_centroid_x",
          "gripper_to_wipe_centroid_y",
          "gripper_to_wipe_centroid_z"};
}

double norm3(const double* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

WipeEnv::WipeEnv(const RobotSpec& robot, const TaskConfig& config)
    : SimEnv("wipe", robot, config, "wipe_scene.xml", false, "wipe_site", robot.mount_height_m,
             kBaseX_m, wipe_object_names()) {
  for (int c = 0; c < 4; ++c)
    corner_geom_[c] = id(mjOBJ_GEOM, "wipe_corner" + std::to_string(c + 1));
  const int sensor = id(mjOBJ_SENSOR, "tool_force");
  force_sensor_adr_ = model_->sensor_adr[sensor];
  first_marker_geom_ = id(mjOBJ_GEOM, "dirt_00");
  for (int i = 0; i < kMarkers; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "dirt_%02d", i);
    const int body = id(mjOBJ_BODY, name);
    if (id(mjOBJ_GEOM, name) != first_marker_geom_ + i || model_->body_mocapid[body] < 0) {
      throw qavatar_msgs::ConfigError(std::string("wipe scene: expected mocap body and geom '") +
                                      name + "' in order");
    }
    marker_mocap_[i] = model_->body_mocapid[body];
  }
  // Geom roles: arm links vs the tool subtree vs everything else.
  const mjModel* m = model_.get();
  const int tool_body = id(mjOBJ_BODY, "wipe_tool");
  geom_role_.assign(m->ngeom, kOther);
  const auto& arm_bodies = arm_->arm_bodies();
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (std::find(arm_bodies.begin(), arm_bodies.end(), b) != arm_bodies.end())
      geom_role_[g] = kArm;
    for (int a = b; a > 0; a = m->body_parentid[a]) {
      if (a == tool_body) geom_role_[g] = kTool;
    }
  }
  finish_spec();
}

double WipeEnv::reward_factor() const {
  const double h = spec_.horizon;
  return config_.reward_scale * h /
         (kMarkers * kUnitWipedReward + h * (0.01 + kTaskCompleteReward));
}

int WipeEnv::wiped_count() const {
  return static_cast<int>(std::count(wiped_.begin(), wiped_.end(), true));
}

void WipeEnv::show_marker(int i, bool visible) {
  model_->geom_rgba[4 * (first_marker_geom_ + i) + 3] = visible ? 1.0f : 0.0f;
}

void WipeEnv::set_marker(int i, const std::array<double, 3>& world) {
  markers_[i] = world;
  wiped_[i] = false;
  double* p = data_->mocap_pos + 3 * marker_mocap_[i];
  for (int k = 0; k < 3; ++k) p[k] = world[k];
  show_marker(i, true);
}

void WipeEnv::randomize(std::mt19937_64& rng) {
  // robosuite's wipe_arena path: a start point and heading, then 0.005 m steps; with
  // probability 0.3 the heading turns by N(0, 0.5); a step that would leave the area turns the
  // heading by N(0, 0.5) again (cumulatively) until it stays inside.
  const double hx = kTableHalfX_m * 0.6 - 0.02;  // sampling area half-sizes (m)
  const double hy = kTableHalfY_m * 0.6 - 0.02;
  std::uniform_real_distribution<double> ux(-hx, hx), uy(-hy, hy), heading_u(-M_PI, M_PI),
      unit(0.0, 1.0);
  std::normal_distribution<double> turn(0.0, 0.5);
  double x = ux(rng), y = uy(rng), heading = heading_u(rng);
  for (int i = 0; i < kMarkers; ++i) {
    if (i > 0) {
      if (unit(rng) > 0.7) heading += turn(rng);
      double nx = x + kMarkerStep_m * std::sin(heading), ny = y + kMarkerStep_m * std::cos(heading);
      while (std::abs(nx) >= hx || std::abs(ny) >= hy) {
        heading += turn(rng);
        nx = x + kMarkerStep_m * std::sin(heading);
        ny = y + kMarkerStep_m * std::cos(heading);
      }
      x = nx;
      y = ny;
    }
    set_marker(i, {kTableX_m + x, y, kTableTop_m});  // centred on the table-top plane
  }
}

void WipeEnv::after_reset() {
  force_bias_ = {0.0, 0.0, 0.0};
  force_bias_pending_ = true;
}

void WipeEnv::before_control_step() {
  // robosuite reads the force on the first substep, after an mj_forward of the state the step
  // starts from: the raw |F| of the penalty and pressing terms.
  forward();
  step_start_force_ = norm3(data_->sensordata + force_sensor_adr_);
}

void WipeEnv::after_control_step() {
  // robosuite takes the bias once the first step's reward and observation are done.
  if (!force_bias_pending_) return;
  const double* f = data_->sensordata + force_sensor_adr_;
  for (int k = 0; k < 3; ++k) force_bias_[k] = f[k];
  force_bias_pending_ = false;
}

WipeEnv::ContactSummary WipeEnv::contacts() const {
  ContactSummary s;
  const mjData* d = data_.get();
  for (int c = 0; c < d->ncon; ++c) {
    const auto r1 = geom_role_[d->contact[c].geom1];
    const auto r2 = geom_role_[d->contact[c].geom2];
    if (r1 == kArm || r2 == kArm) s.arm = true;
    if (r1 == kTool || r2 == kTool) ++s.tool;
  }
  return s;
}

bool WipeEnv::tool_in_contact() const { return contacts().tool > 0; }

void WipeEnv::pad_face(double centre[3], double normal[3]) const {
  const double* c1 = data_->geom_xpos + 3 * corner_geom_[0];
  const double* c2 = data_->geom_xpos + 3 * corner_geom_[1];
  const double* c4 = data_->geom_xpos + 3 * corner_geom_[3];
  const double e1[3] = {c1[0] - c2[0], c1[1] - c2[1], c1[2] - c2[2]};
  const double e2[3] = {c4[0] - c2[0], c4[1] - c2[1], c4[2] - c2[2]};
  normal[0] = e1[1] * e2[2] - e1[2] * e2[1];
  normal[1] = e1[2] * e2[0] - e1[0] * e2[2];
  normal[2] = e1[0] * e2[1] - e1[1] * e2[0];
  const double len = norm3(normal);
  for (int k = 0; k < 3; ++k) normal[k] /= len;
  for (int k = 0; k < 3; ++k) {
    centre[k] = 0.0;
    for (int c = 0; c < 4; ++c) centre[k] += 0.25 * data_->geom_xpos[3 * corner_geom_[c] + k];
  }
}

// robosuite's test: the marker centre strictly between 0 and 0.02 m above the face plane (along
// the normal toward the hand) and its projection strictly inside the corner rectangle.
bool WipeEnv::inside_face(const double n[3], const std::array<double, 3>& marker) const {
  const double* c2 = data_->geom_xpos + 3 * corner_geom_[1];
  const double v[3] = {marker[0] - c2[0], marker[1] - c2[1], marker[2] - c2[2]};
  const double height = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
  if (!(height > 0.0 && height < kWipeDepth_m)) return false;
  const double* c1 = data_->geom_xpos + 3 * corner_geom_[0];
  const double* c4 = data_->geom_xpos + 3 * corner_geom_[3];
  const double e1[3] = {c1[0] - c2[0], c1[1] - c2[1], c1[2] - c2[2]};
  const double e2[3] = {c4[0] - c2[0], c4[1] - c2[1], c4[2] - c2[2]};
  const double t1 = (v[0] * e1[0] + v[1] * e1[1] + v[2] * e1[2]) / norm3(e1) / norm3(e1);
  const double t2 = (v[0] * e2[0] + v[1] * e2[1] + v[2] * e2[2]) / norm3(e2) / norm3(e2);
  return t1 > 0.0 && t1 < 1.0 && t2 > 0.0 && t2 < 1.0;
}

bool WipeEnv::unwiped_stats(double centroid[3], double* radius) const {
  int count = 0;
  centroid[0] = centroid[1] = centroid[2] = 0.0;
  for (int i = 0; i < kMarkers; ++i) {
    if (wiped_[i]) continue;
    for (int k = 0; k < 3; ++k) centroid[k] += markers_[i][k];
    ++count;
  }
  *radius = 0.0;
  if (count == 0) return false;
  for (int k = 0; k < 3; ++k) centroid[k] /= count;
  for (int i = 0; i < kMarkers; ++i) {
    if (wiped_[i]) continue;
    const double v[3] = {markers_[i][0] - centroid[0], markers_[i][1] - centroid[1],
                         markers_[i][2] - centroid[2]};
    *radius = std::max(*radius, norm3(v));
  }
  return true;
}

bool WipeEnv::near_joint_limit() const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  for (int j : arm_->joint_ids()) {
    const double q = d->qpos[m->jnt_qposadr[j]];
    if (!(q - m->jnt_range[2 * j] > kJointLimitMargin_rad &&
          m->jnt_range[2 * j + 1] - q > kJointLimitMargin_rad)) {
      return true;
    }
  }
  return false;
}

int WipeEnv::wipe_covered_markers() {
  double face[3], n[3];
  pad_face(face, n);
  int wiped = 0;
  for (int i = 0; i < kMarkers; ++i) {
    if (wiped_[i] || !inside_face(n, markers_[i])) continue;
    wiped_[i] = true;
    show_marker(i, false);
    ++wiped;
  }
  return wiped;
}

// robosuite's: a small bonus for touching with force, a penalty above the maximum force, and a
// pressure bonus (more with many contacts).
double WipeEnv::force_reward(double force, int ncon) const {
  double reward = 0.0;
  if (ncon != 0 && force_contact()) reward += 0.01;
  if (force > kMaxForce_n) {
    reward -= 0.05 * force;
  } else if (force > kPressureForce_n && ncon > 1) {
    reward += 0.01 + 0.01 * force;
    if (ncon > 50) reward += 0.1;
  }
  return reward;
}

Evaluation WipeEnv::evaluate() {
  const mjData* d = data_.get();
  Evaluation e;
  const ContactSummary con = contacts();
  const int ncon = d->ncon;  // robosuite counts the whole scene's contacts
  const bool near_limit = near_joint_limit();
  const double force = step_start_force_;  // raw |F| at the start of the step
  int new_wiped = 0;
  double r = 0.0;
  if (con.arm || near_limit) {
    r = kArmPenalty;
    e.terminated = true;
  } else {
    if (ncon != 0) new_wiped = wipe_covered_markers();
    r += kUnitWipedReward * new_wiped;
    double centroid[3], radius;
    const bool remaining = unwiped_stats(centroid, &radius);
    if (remaining && config_.reward_shaping) {
      const double* eef = d->site_xpos + 3 * arm_->eef_site();
      const double v[3] = {centroid[0] - eef[0], centroid[1] - eef[1], centroid[2] - eef[2]};
      r += 5.0 * (1.0 - std::tanh(5.0 * norm3(v)));
    }
    const double fr = config_.reward_shaping ? force_reward(force, ncon) : 0.0;
    r += fr;
    e.metrics["force_reward"] = fr;
    if (!remaining) {
      r += kTaskCompleteReward;
      e.terminated = true;
      e.success = true;
    }
  }
  e.metrics["reward_unscaled"] = r;
  e.reward = r * reward_factor();
  e.metrics["new_wiped"] = new_wiped;
  e.metrics["wiped"] = wiped_count();
  e.metrics["arm_contact"] = con.arm ? 1.0 : 0.0;
  e.metrics["joint_limit"] = near_limit ? 1.0 : 0.0;
  e.metrics["contacts"] = ncon;
  e.metrics["tool_contacts"] = con.tool;
  e.metrics["force_n"] = force;
  return e;
}

void WipeEnv::object_observation(double* out) const {
  double centroid[3], radius;
  unwiped_stats(centroid, &radius);
  out[0] = static_cast<double>(wiped_count()) / kMarkers;
  out[1] = radius;
  const double* eef = data_->site_xpos + 3 * arm_->eef_site();
  for (int k = 0; k < 3; ++k) {
    out[2 + k] = centroid[k];
    out[5 + k] = centroid[k] - eef[k];  // the centroid is 0 once all are wiped: -eef_pos
  }
}

bool WipeEnv::force_contact() const {
  const double* f = data_->sensordata + force_sensor_adr_;
  const double df[3] = {f[0] - force_bias_[0], f[1] - force_bias_[1], f[2] - force_bias_[2]};
  return norm3(df) > kContactForce_n;
}

// robosuite's `contact`: a force test on the tool's sensor, not a geometric one.
void WipeEnv::proprio_tail(double* out) const { out[0] = force_contact() ? 1.0 : 0.0; }

std::vector<std::string> WipeEnv::proprio_tail_names() const { return {"contact"}; }

}  // namespace qavatar_sim
