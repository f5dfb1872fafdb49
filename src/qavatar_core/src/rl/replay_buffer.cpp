#include "qavatar_core/rl/replay_buffer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "qavatar_core/io/checkpoint.hpp"

namespace qavatar_core {

ReplayBuffer::ReplayBuffer(int64_t capacity, int64_t obs_dim, int64_t act_dim,
                           bool truncation_is_terminal)
    : capacity_(capacity),
      layout_{obs_dim, act_dim},
      truncation_is_terminal_(truncation_is_terminal) {
  if (capacity <= 0) throw std::invalid_argument("replay buffer capacity must be positive");
  if (obs_dim <= 0 || act_dim <= 0)
    throw std::invalid_argument("replay buffer dims must be positive");
}

void ReplayBuffer::ensure_rows(int64_t rows) {
  if (rows <= allocated_rows_) return;
  const int64_t grown =
      std::min(capacity_, std::max<int64_t>(rows, std::max<int64_t>(1024, 2 * allocated_rows_)));
  obs_.resize(static_cast<size_t>(grown * layout_.obs_dim));
  next_obs_.resize(static_cast<size_t>(grown * layout_.obs_dim));
  action_.resize(static_cast<size_t>(grown * layout_.act_dim));
  reward_.resize(static_cast<size_t>(grown));
  terminated_.resize(static_cast<size_t>(grown));
  truncated_.resize(static_cast<size_t>(grown));
  allocated_rows_ = grown;
}

void ReplayBuffer::add(const double* observation, const double* action, double reward,
                       const double* next_observation, bool terminated, bool truncated) {
  ensure_rows(next_ + 1);
  const int64_t od = layout_.obs_dim, ad = layout_.act_dim;
  for (int64_t i = 0; i < od; ++i) {
    obs_[next_ * od + i] = static_cast<float>(observation[i]);
    next_obs_[next_ * od + i] = static_cast<float>(next_observation[i]);
  }
  for (int64_t i = 0; i < ad; ++i) action_[next_ * ad + i] = static_cast<float>(action[i]);
  reward_[next_] = static_cast<float>(reward);
  terminated_[next_] = terminated ? 1 : 0;
  truncated_[next_] = truncated ? 1 : 0;
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
  ++total_added_;
}

void ReplayBuffer::add(const Transition& t) {
  if (static_cast<int64_t>(t.observation.size()) != layout_.obs_dim ||
      static_cast<int64_t>(t.next_observation.size()) != layout_.obs_dim ||
      static_cast<int64_t>(t.action.size()) != layout_.act_dim) {
    throw std::invalid_argument(
        "transition sizes (obs " + std::to_string(t.observation.size()) + ", action " +
        std::to_string(t.action.size()) + ", next_obs " +
        std::to_string(t.next_observation.size()) + ") do not match the buffer (obs " +
        std::to_string(layout_.obs_dim) + ", action " + std::to_string(layout_.act_dim) + ")");
  }
  add(t.observation.data(), t.action.data(), t.reward, t.next_observation.data(), t.terminated,
      t.truncated);
}

int64_t ReplayBuffer::newest_index() const {
  if (size_ == 0) return -1;
  return (next_ + capacity_ - 1) % capacity_;
}

bool ReplayBuffer::write_row(int64_t index, float* out) const {
  const int64_t od = layout_.obs_dim, ad = layout_.act_dim;
  std::memcpy(out + layout_.obs_col(), &obs_[index * od], sizeof(float) * od);
  std::memcpy(out + layout_.action_col(), &action_[index * ad], sizeof(float) * ad);
  out[layout_.reward_col()] = reward_[index];
  const bool done = terminated_[index] || (truncation_is_terminal_ && truncated_[index]);
  out[layout_.mask_col()] = done ? 0.0f : 1.0f;
  std::memcpy(out + layout_.next_obs_col(), &next_obs_[index * od], sizeof(float) * od);
  bool finite = true;
  for (int64_t i = 0; i < layout_.width(); ++i) finite &= std::isfinite(out[i]);
  return finite;
}

bool ReplayBuffer::sample(int64_t batch_size, std::mt19937_64& rng, float* out) const {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::sample on an empty buffer");
  std::uniform_int_distribution<int64_t> pick(0, size_ - 1);
  bool finite = true;
  for (int64_t b = 0; b < batch_size; ++b)
    finite &= write_row(pick(rng), out + b * layout_.width());
  return finite;
}

bool ReplayBuffer::sample_with_newest(int64_t batch_size, std::mt19937_64& rng, float* out) const {
  if (batch_size < 1) throw std::invalid_argument("mapping batch needs at least one row");
  bool finite = batch_size > 1 ? sample(batch_size - 1, rng, out) : true;
  finite &= write_row(newest_index(), out + (batch_size - 1) * layout_.width());
  return finite;
}

bool ReplayBuffer::copy_rows(int64_t begin, int64_t count, float* out) const {
  if (begin < 0 || count < 0 || begin + count > size_)
    throw std::out_of_range("ReplayBuffer::copy_rows range");
  const int64_t oldest = size_ < capacity_ ? 0 : next_;
  bool finite = true;
  for (int64_t i = 0; i < count; ++i) {
    finite &= write_row((oldest + begin + i) % capacity_, out + i * layout_.width());
  }
  return finite;
}

bool ReplayBuffer::copy_rows_at(const int64_t* indices, int64_t count, float* out) const {
  bool finite = true;
  for (int64_t i = 0; i < count; ++i) {
    if (indices[i] < 0 || indices[i] >= size_)
      throw std::out_of_range("ReplayBuffer::copy_rows_at index");
    finite &= write_row(indices[i], out + i * layout_.width());
  }
  return finite;
}

void ReplayBuffer::write_sections(CheckpointWriter& writer) const {
  ByteWriter meta;
  meta.put<int64_t>(capacity_);
  meta.put<int64_t>(layout_.obs_dim);
  meta.put<int64_t>(layout_.act_dim);
  meta.put<int64_t>(size_);
  meta.put<int64_t>(next_);
  meta.put<int64_t>(total_added_);
  meta.put<uint8_t>(truncation_is_terminal_ ? 1 : 0);
  writer.add("replay.meta", meta.bytes());
  const size_t n = static_cast<size_t>(size_);
  const size_t od = static_cast<size_t>(layout_.obs_dim), ad = static_cast<size_t>(layout_.act_dim);
  writer.add_pieces("replay.data", {{obs_.data(), n * od * sizeof(float)},
                                    {action_.data(), n * ad * sizeof(float)},
                                    {reward_.data(), n * sizeof(float)},
                                    {next_obs_.data(), n * od * sizeof(float)},
                                    {terminated_.data(), n},
                                    {truncated_.data(), n}});
}

void ReplayBuffer::read_sections(const CheckpointReader& reader) {
  ByteReader meta(reader.section("replay.meta"), "replay.meta");
  const auto capacity = meta.get<int64_t>();
  const auto obs_dim = meta.get<int64_t>();
  const auto act_dim = meta.get<int64_t>();
  const auto size = meta.get<int64_t>();
  const auto next = meta.get<int64_t>();
  const auto total_added = meta.get<int64_t>();
  meta.get<uint8_t>();  // truncation_is_terminal at save time: the configured value applies
  std::string mismatch;
  auto compare = [&](const char* name, int64_t found, int64_t expected) {
    if (found != expected) {
      mismatch += std::string(mismatch.empty() ? "" : "; ") + name + ": checkpoint " +
                  std::to_string(found) + ", expected " + std::to_string(expected);
    }
  };
  compare("replay.obs_dim", obs_dim, layout_.obs_dim);
  compare("replay.act_dim", act_dim, layout_.act_dim);
  compare("replay.capacity", capacity, capacity_);
  if (!mismatch.empty())
    throw CheckpointError("replay buffer in " + reader.path() + " does not match: " + mismatch);
  if (size < 0 || size > capacity || next < 0 || next >= capacity) {
    throw CheckpointError("replay buffer in " + reader.path() + " has inconsistent counters");
  }
  const std::string& data = reader.section("replay.data");
  const size_t n = static_cast<size_t>(size);
  const size_t od = static_cast<size_t>(obs_dim), ad = static_cast<size_t>(act_dim);
  const size_t expected = n * (2 * od + ad + 1) * sizeof(float) + 2 * n;
  if (data.size() != expected) {
    throw CheckpointError("replay buffer in " + reader.path() + ": section replay.data has " +
                          std::to_string(data.size()) + " bytes, expected " +
                          std::to_string(expected));
  }
  allocated_rows_ = 0;
  obs_.clear();
  next_obs_.clear();
  action_.clear();
  reward_.clear();
  terminated_.clear();
  truncated_.clear();
  ensure_rows(std::max<int64_t>(size, 1));
  const char* p = data.data();
  auto take = [&p](void* dst, size_t bytes) {
    std::memcpy(dst, p, bytes);
    p += bytes;
  };
  take(obs_.data(), n * od * sizeof(float));
  take(action_.data(), n * ad * sizeof(float));
  take(reward_.data(), n * sizeof(float));
  take(next_obs_.data(), n * od * sizeof(float));
  take(terminated_.data(), n);
  take(truncated_.data(), n);
  size_ = size;
  next_ = next;
  total_added_ = total_added;
}

void ReplayBuffer::save(const std::string& path) const {
  CheckpointWriter writer(path);
  Manifest manifest{{"kind", "replay_buffer"},
                    {"obs_dim", std::to_string(layout_.obs_dim)},
                    {"act_dim", std::to_string(layout_.act_dim)},
                    {"size", std::to_string(size_)}};
  writer.add("manifest", format_manifest(manifest));
  write_sections(writer);
  writer.commit();
}

void ReplayBuffer::load(const std::string& path) {
  CheckpointReader reader(path);
  read_sections(reader);
}

}  // namespace qavatar_core
