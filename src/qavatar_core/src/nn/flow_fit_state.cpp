// A flow fit's resumable state on disk: the authors' schedule runs for days on a CPU, across
// processes and sessions, and must continue exactly where it stopped.
#include <cstdio>
#include <string>

#include "qavatar_core/io/checkpoint.hpp"
#include "qavatar_core/nn/flow.hpp"
#include "qavatar_msgs/errors.hpp"

namespace qavatar_core {

namespace {

constexpr const char* kKind = "realnvp_fit_state";

// A tensor's values in its own dtype (float32 or float64): element size, count, bytes. An
// undefined tensor is written as count -1.
void put_values(ByteWriter& w, const torch::Tensor& t) {
  if (!t.defined()) {
    w.put<int64_t>(-1);
    return;
  }
  const torch::Tensor c = t.contiguous();
  w.put<int64_t>(c.numel());
  w.put<int64_t>(static_cast<int64_t>(c.element_size()));
  w.put_bytes(c.data_ptr(), static_cast<size_t>(c.numel()) * c.element_size());
}

torch::Tensor get_values(ByteReader& r, int64_t expected, const std::string& what) {
  const auto n = r.get<int64_t>();
  if (n == -1) return {};
  const auto size = r.get<int64_t>();
  if (n != expected || (size != 4 && size != 8))
    throw CheckpointError(what + ": " + std::to_string(n) + " values of " + std::to_string(size) +
                          " bytes, expected " + std::to_string(expected));
  torch::Tensor t = torch::empty({n}, size == 8 ? torch::kFloat64 : torch::kFloat32);
  r.get_bytes(t.data_ptr(), static_cast<size_t>(n * size));
  return t;
}

std::string shape_text(const RealNvp& flow) {
  const FlowShape& s = flow.shape();
  return std::to_string(s.dim) + "x" + std::to_string(s.couplings) + "x" +
         std::to_string(s.hidden) + (flow.dtype() == torch::kFloat64 ? " float64" : " float32");
}

}  // namespace

std::string tensor_digest(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kFloat64).contiguous();
  uint32_t crc = crc32(c.data_ptr<double>(), static_cast<size_t>(c.numel()) * sizeof(double));
  for (int64_t d : c.sizes()) crc = crc32(&d, sizeof d, crc);
  char hex[16];
  std::snprintf(hex, sizeof hex, "%08x", crc);
  return hex;
}

void save_flow_fit_state(const std::string& path, const FlowFitState& st, const RealNvp& flow,
                         const std::string& data_digest) {
  CheckpointWriter writer(path);
  writer.add("manifest",
             format_manifest({{"format_version", std::to_string(kCheckpointFormatVersion)},
                              {"kind", kKind},
                              {"flow", shape_text(flow)},
                              {"data_digest", data_digest},
                              {"epochs_done", std::to_string(st.epochs_done)}}));
  ByteWriter v;
  for (const torch::Tensor* t : {&st.params, &st.best_params, &st.exp_avg, &st.exp_avg_sq})
    put_values(v, *t);
  writer.add("fit.values", v.bytes());
  ByteWriter c;
  c.put<int64_t>(st.epochs_done);
  c.put<int64_t>(st.adam_steps);
  c.put<double>(st.best_val);
  c.put<int64_t>(st.best_epoch);
  c.put<int64_t>(st.since_best);
  c.put<int64_t>(st.skipped_steps);
  const torch::Tensor g = st.generator_state.contiguous();
  c.put<int64_t>(g.numel());
  c.put_bytes(g.data_ptr<uint8_t>(), static_cast<size_t>(g.numel()));
  c.put<int64_t>(static_cast<int64_t>(st.curve.size()));
  for (const FlowEpoch& e : st.curve) c.put<FlowEpoch>(e);
  writer.add("fit.counters", c.bytes());
  writer.commit();
}

FlowFitState load_flow_fit_state(const std::string& path, const RealNvp& flow,
                                 const std::string& data_digest) {
  CheckpointReader reader(path);
  Manifest m = parse_manifest(reader.section("manifest"));
  if (m["kind"] != kKind)
    throw qavatar_msgs::ConfigError("file " + path + " is not a flow fit state (kind '" +
                                    m["kind"] + "')");
  if (m["flow"] != shape_text(flow))
    throw qavatar_msgs::ConfigError(path + " is the fit of a " + m["flow"] + " flow, this one is " +
                                    shape_text(flow));
  if (m["data_digest"] != data_digest)
    throw qavatar_msgs::ConfigError(path + " was fitted to other data (digest " + m["data_digest"] +
                                    ", these are " + data_digest + ")");
  FlowFitState st;
  const int64_t n = flow.parameters().numel();
  ByteReader v(reader.section("fit.values"), path + ": fit.values");
  for (torch::Tensor* t : {&st.params, &st.best_params, &st.exp_avg, &st.exp_avg_sq})
    *t = get_values(v, n, path + ": fit.values");
  if (!st.params.defined() || !st.exp_avg.defined() || !st.exp_avg_sq.defined())
    throw CheckpointError(path + ": fit.values lacks the parameters or Adam's moments");
  ByteReader c(reader.section("fit.counters"), path + ": fit.counters");
  st.epochs_done = c.get<int64_t>();
  st.adam_steps = c.get<int64_t>();
  st.best_val = c.get<double>();
  st.best_epoch = c.get<int64_t>();
  st.since_best = c.get<int64_t>();
  st.skipped_steps = c.get<int64_t>();
  st.generator_state = torch::empty({c.get<int64_t>()}, torch::kUInt8);
  c.get_bytes(st.generator_state.data_ptr<uint8_t>(),
              static_cast<size_t>(st.generator_state.numel()));
  st.curve.resize(static_cast<size_t>(c.get<int64_t>()));
  for (FlowEpoch& e : st.curve) e = c.get<FlowEpoch>();
  return st;
}

}  // namespace qavatar_core
