#include "qavatar_core/io/state_list.hpp"

#include <sstream>

namespace qavatar_core {

void StateList::add(std::string section, Encode encode, Decode decode) {
  entries_.push_back({std::move(section), std::move(encode), std::move(decode)});
}

void StateList::tensor(std::string section, torch::Tensor target) {
  const std::string name = section;
  add(
      std::move(section), [target](ByteWriter& w) { put_tensor(w, target); },
      [target, name](ByteReader& r) -> std::function<void()> {
        const torch::Tensor staged = get_tensor(r, target.numel(), name);
        return [target, staged] {
          torch::NoGradGuard no_grad;
          torch::Tensor(target).copy_(staged.view(target.sizes()));
        };
      });
}

void StateList::save(CheckpointWriter& writer) const {
  for (const auto& e : entries_) {
    ByteWriter w;
    e.encode(w);
    writer.add(e.section, w.bytes());
  }
}

void StateList::load(const CheckpointReader& reader) const {
  std::vector<std::function<void()>> apply;
  apply.reserve(entries_.size());
  for (const auto& e : entries_) {
    ByteReader r(reader.section(e.section), e.section);
    apply.push_back(e.decode(r));
  }
  for (auto& a : apply) a();
}

void StateList::random(std::string section, torch::Generator* generator, std::mt19937_64* engine) {
  add(
      std::move(section),
      [=](ByteWriter& w) {
        const torch::Tensor g = generator->get_state();
        w.put<int64_t>(g.numel());
        w.put_bytes(g.data_ptr<uint8_t>(), static_cast<size_t>(g.numel()));
        std::ostringstream text;
        text << *engine;
        w.put_string(text.str());
      },
      [=](ByteReader& r) -> std::function<void()> {
        const auto size = r.get<int64_t>();
        if (size != generator->get_state().numel())
          throw CheckpointError("rng: torch generator state has another size");
        torch::Tensor g = torch::empty({size}, torch::kUInt8);
        r.get_bytes(g.data_ptr<uint8_t>(), static_cast<size_t>(size));
        std::mt19937_64 staged;
        std::istringstream text(r.get_string());
        text >> staged;
        if (text.fail()) throw CheckpointError("rng: bad sampling RNG state");
        return [=] {
          generator->set_state(g);
          *engine = staged;
        };
      });
}

void put_tensor(ByteWriter& w, const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous();
  w.put<int64_t>(c.numel());
  w.put_bytes(c.data_ptr<float>(), sizeof(float) * static_cast<size_t>(c.numel()));
}

torch::Tensor get_tensor(ByteReader& r, int64_t expected_numel, const std::string& what) {
  const auto n = r.get<int64_t>();
  if (n != expected_numel) {
    throw CheckpointError("checkpoint tensor " + what + " has " + std::to_string(n) +
                          " values, expected " + std::to_string(expected_numel));
  }
  torch::Tensor t = torch::empty({n}, torch::kFloat32);
  r.get_bytes(t.data_ptr<float>(), sizeof(float) * static_cast<size_t>(n));
  return t;
}

}  // namespace qavatar_core
