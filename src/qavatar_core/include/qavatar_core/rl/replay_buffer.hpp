#pragma once

// A float32 ring buffer of transitions with uniform and "mapping batch" sampling. No
// LibTorch: batches are written into a caller's row-major float buffer (see BatchLayout),
// which SAC wraps as a tensor without copying.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace qavatar_core {

class CheckpointWriter;
class CheckpointReader;

struct Transition {
  std::vector<double> observation;  // [obs_dim]
  std::vector<double> action;       // [act_dim], as applied (normalised, [-1, 1])
  double reward = 0.0;
  std::vector<double> next_observation;  // [obs_dim]
  bool terminated = false;               // terminal state: no bootstrap
  bool truncated = false;                // time limit: bootstrap unless configured otherwise
};

// Columns of one sampled row: [obs | action | reward | mask | next_obs], so obs and action
// are adjacent (the critic input is a view, no concatenation). mask = 1 - done, where done
// is `terminated`, or `terminated || truncated` when truncation is treated as terminal.
struct BatchLayout {
  int64_t obs_dim = 0;
  int64_t act_dim = 0;
  int64_t obs_col() const { return 0; }
  int64_t action_col() const { return obs_dim; }
  int64_t reward_col() const { return obs_dim + act_dim; }
  int64_t mask_col() const { return obs_dim + act_dim + 1; }
  int64_t next_obs_col() const { return obs_dim + act_dim + 2; }
  int64_t width() const { return 2 * obs_dim + act_dim + 2; }
};

class ReplayBuffer {
 public:
  static constexpr int64_t kDefaultCapacity = 1000000;

  // Memory grows with use up to `capacity` transitions; then the oldest is overwritten.
  ReplayBuffer(int64_t capacity, int64_t obs_dim, int64_t act_dim,
               bool truncation_is_terminal = false);

  // Stores one transition (values cast to float32). Sizes are checked (std::invalid_argument).
  void add(const double* observation, const double* action, double reward,
           const double* next_observation, bool terminated, bool truncated);
  void add(const Transition& t);

  // Writes `batch_size` rows drawn uniformly with replacement into out [batch_size, width].
  // Returns false (and writes nothing meaningful) when a row holds NaN/Inf. Requires size() > 0.
  bool sample(int64_t batch_size, std::mt19937_64& rng, float* out) const;
  // The mapping batch: batch_size - 1 uniform rows, then the newest transition as the last row.
  bool sample_with_newest(int64_t batch_size, std::mt19937_64& rng, float* out) const;
  // Writes rows [begin, begin + count) in storage order (oldest first) into out.
  bool copy_rows(int64_t begin, int64_t count, float* out) const;
  // Writes the rows at the given storage indices (each in [0, size())) into out.
  bool copy_rows_at(const int64_t* indices, int64_t count, float* out) const;

  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }
  int64_t obs_dim() const { return layout_.obs_dim; }
  int64_t act_dim() const { return layout_.act_dim; }
  const BatchLayout& layout() const { return layout_; }
  bool truncation_is_terminal() const { return truncation_is_terminal_; }
  // Index in storage of the most recently added transition (-1 when empty).
  int64_t newest_index() const;
  int64_t total_added() const { return total_added_; }

  // Standalone file (atomic, checksummed; see io/checkpoint.hpp).
  void save(const std::string& path) const;
  void load(const std::string& path);
  // As sections "replay.*" of a larger checkpoint.
  void write_sections(CheckpointWriter& writer) const;
  void read_sections(const CheckpointReader& reader);

 private:
  void ensure_rows(int64_t rows);
  // Writes storage row `index` into `out` (width floats); false when non-finite.
  bool write_row(int64_t index, float* out) const;

  int64_t capacity_;
  BatchLayout layout_;
  bool truncation_is_terminal_;
  int64_t size_ = 0;         // stored transitions, <= capacity_
  int64_t next_ = 0;         // storage index the next add writes
  int64_t total_added_ = 0;  // all adds, including overwritten ones
  int64_t allocated_rows_ = 0;
  std::vector<float> obs_;           // [allocated, obs_dim]
  std::vector<float> action_;        // [allocated, act_dim]
  std::vector<float> reward_;        // [allocated]
  std::vector<float> next_obs_;      // [allocated, obs_dim]
  std::vector<uint8_t> terminated_;  // [allocated]
  std::vector<uint8_t> truncated_;   // [allocated]
};

}  // namespace qavatar_core
