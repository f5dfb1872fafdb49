#pragma once

// The paper's arm-task results (UR5e target, Panda source), to print beside ours.
// Source: QAvatar, "Cross-Domain Policy Optimization via Bellman Consistency and Hybrid
// Critics" (ICLR 2026): its time-to-threshold and final-reward tables (100k target steps,
// 5 seeds), as transcribed in ../shared/reference/qavatar_method.md.
#include <array>
#include <string>

namespace qavatar_bringup::report {

struct PaperScore {
  double mean;
  double std;
};

struct PaperTaskResult {
  const char* task;  // our task name
  const char* robot;
  double threshold;
  double steps_qavatar;  // target-domain steps to the threshold
  double steps_sac;
  PaperScore final_qavatar;
  PaperScore final_sac;
  PaperScore final_ft;
};

inline constexpr std::array<PaperTaskResult, 2> kPaperResults{{
    {"door", "ur5e", 90.0, 48000, 98000, {216.6, 131.3}, {94.8, 23.9}, {129.9, 34.6}},
    {"wipe", "ur5e", 45.0, 72000, 98000, {76.6, 13.5}, {47.6, 11.0}, {42.1, 15.4}},
}};
inline constexpr int kPaperSeeds = 5;
inline constexpr int kPaperTargetSteps = 100000;

inline const PaperTaskResult* paper_result(const std::string& task, const std::string& robot) {
  for (const auto& r : kPaperResults) {
    if (task == r.task && robot == r.robot) return &r;
  }
  return nullptr;
}

}  // namespace qavatar_bringup::report
