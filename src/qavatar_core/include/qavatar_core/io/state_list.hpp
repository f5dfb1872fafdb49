#pragma once

// One list of a checkpointed object's state. Each entry names a checkpoint section and binds
// the variables it holds, so saving and loading walk the same list and cannot drift apart.
// Loading decodes every entry into staging first and applies them only when all decoded: a
// truncated, corrupt or mismatched file leaves the object as it was.
#include <functional>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "qavatar_core/nn/torch_api.hpp"

#include "qavatar_core/io/checkpoint.hpp"

namespace qavatar_core {

class StateList {
 public:
  // Decodes a section into staging and returns the step that applies it.
  using Decode = std::function<std::function<void()>(ByteReader&)>;
  using Encode = std::function<void(ByteWriter&)>;

  // Any section: how to write it, and how to read it back.
  void add(std::string section, Encode encode, Decode decode);
  // Trivially copyable values, in order (e.g. counters).
  template <typename... T>
  void values(std::string section, T*... fields);
  // A float32 tensor of fixed size, copied in place on load (e.g. flat network parameters).
  void tensor(std::string section, torch::Tensor target);
  // Random number generators: a torch generator's state and a std engine's.
  void random(std::string section, torch::Generator* generator, std::mt19937_64* engine);

  void save(CheckpointWriter& writer) const;
  // Throws CheckpointError (naming the section) and changes nothing when any entry fails.
  void load(const CheckpointReader& reader) const;

 private:
  struct Entry {
    std::string section;
    Encode encode;
    Decode decode;
  };
  std::vector<Entry> entries_;
};

// Float32 tensor <-> bytes: numel (int64) then the raw values.
void put_tensor(ByteWriter& w, const torch::Tensor& t);
torch::Tensor get_tensor(ByteReader& r, int64_t expected_numel, const std::string& what);

template <typename... T>
void StateList::values(std::string section, T*... fields) {
  add(
      std::move(section), [=](ByteWriter& w) { (w.put<T>(*fields), ...); },
      [=](ByteReader& r) -> std::function<void()> {
        // Braced initialisation reads the fields in order.
        auto staged = std::make_shared<std::tuple<T...>>(std::tuple<T...>{r.get<T>()...});
        return [=] { std::tie(*fields...) = *staged; };
      });
}

}  // namespace qavatar_core
