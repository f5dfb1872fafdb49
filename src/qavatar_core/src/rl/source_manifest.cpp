#include "qavatar_core/rl/source_manifest.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "qavatar_core/io/atomic_file.hpp"
#include "qavatar_core/io/checkpoint.hpp"
#include "qavatar_core/rl/sac_config.hpp"
#include "qavatar_msgs/errors.hpp"
#include "rl/source_manifest_yaml.hpp"

namespace qavatar_core {

namespace {

using qavatar_msgs::ConfigError;

YAML::Node load_yaml(const std::string& path) {
  if (!std::filesystem::exists(path)) throw ConfigError("source manifest " + path + " not found");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError("source manifest " + path + ": " + e.what());
  }
}

template <typename T>
T field(const YAML::Node& node, const std::string& key, const std::string& path) {
  const YAML::Node v = node[key];
  if (!v) throw ConfigError("source manifest " + path + ": missing '" + key + "'");
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError("source manifest " + path + ": '" + key + "' has the wrong type");
  }
}

// A flow file the set names, as a path of the source directory; it must exist.
std::string flow_file(const YAML::Node& part, const SourceManifest& m, const std::string& what) {
  if (!part) throw ConfigError("source manifest " + m.manifest_path + ": no " + what + " flow");
  const std::string file = m.dir + "/" + field<std::string>(part, "file", m.manifest_path);
  if (!std::filesystem::exists(file))
    throw ConfigError("flow " + file + " (" + what + "), named in " + m.manifest_path +
                      ", not found: run qavatar fit-flow --source " + m.dir);
  return file;
}

}  // namespace

SourceManifest read_source_manifest(const std::string& dir) {
  SourceManifest m;
  m.dir = dir;
  m.manifest_path = dir + "/manifest.yaml";
  const YAML::Node y = load_yaml(m.manifest_path);
  m.task = field<std::string>(y, "task", m.manifest_path);
  m.robot = field<std::string>(y, "robot", m.manifest_path);
  m.task_version = field<int>(y, "task_version", m.manifest_path);
  m.obs_dim = field<int64_t>(y, "obs_dim", m.manifest_path);
  m.act_dim = field<int64_t>(y, "act_dim", m.manifest_path);
  m.checkpoint = dir + "/" + field<std::string>(y, "checkpoint", m.manifest_path);
  const Manifest ck = read_checkpoint_manifest(m.checkpoint);
  auto ck_field = [&](const char* key, const std::string& fallback) {
    auto it = ck.find(key);
    return it == ck.end() ? fallback : it->second;
  };
  const std::string ck_dims = ck_field("obs_dim", "?") + "/" + ck_field("act_dim", "?");
  const std::string mf_dims = std::to_string(m.obs_dim) + "/" + std::to_string(m.act_dim);
  if (ck_dims != mf_dims)
    throw ConfigError("source " + dir + ": manifest.yaml says obs/act " + mf_dims + ", " +
                      m.checkpoint + " holds " + ck_dims);
  const std::string ck_version = ck_field("task_version", "1");
  if (ck_version != std::to_string(m.task_version))
    throw ConfigError("source " + dir + ": manifest.yaml says task version " +
                      std::to_string(m.task_version) + ", " + m.checkpoint + " says " + ck_version);
  return m;
}

void require_source_fits(const SourceManifest& m, const EnvSpec& spec) {
  require_compatible(SacDims{m.obs_dim, m.act_dim, spec.gamma, m.task, m.robot, m.task_version},
                     spec, m.manifest_path);
}

FlowSetFiles read_flow_set(const SourceManifest& m, const std::string& set) {
  const YAML::Node flows = load_yaml(m.manifest_path)["flows"];
  if (!flows || !flows[set])
    throw ConfigError("source " + m.dir + " has no fitted flows of profile '" + set + "' in " +
                      m.manifest_path + ": run qavatar fit-flow --source " + m.dir + " --profile " +
                      set);
  const YAML::Node p = flows[set];
  const std::string kind = field<std::string>(p, "kind", m.manifest_path);
  FlowSetFiles files;
  if (kind == "separate") {
    files.state = flow_file(p["state"], m, "state");
    files.action = flow_file(p["action"], m, "action");
  } else if (kind == "joint") {
    files.joint = true;
    files.joint_file = flow_file(p["joint"], m, "state-action");
  } else {
    throw ConfigError("source manifest " + m.manifest_path + ": flows." + set + ".kind '" + kind +
                      "' is not separate or joint");
  }
  return files;
}

void rewrite_flow_set(const SourceManifest& m, const std::string& set,
                      const std::function<void(YAML::Emitter&, const YAML::Node& old)>& emit) {
  std::ifstream in(m.manifest_path);
  std::stringstream text;
  text << in.rdbuf();
  std::string head;
  std::istringstream lines(text.str());
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("flows:", 0) == 0) break;
    head += line + "\n";
  }
  YAML::Node flows = YAML::Load(text.str())["flows"];
  if (!flows) flows = YAML::Node(YAML::NodeType::Map);
  const YAML::Node old = static_cast<const YAML::Node&>(flows)[set];  // const: no insertion
  YAML::Emitter y;
  y.SetDoublePrecision(6);
  y << YAML::BeginMap << YAML::Key << "flows" << YAML::Value << YAML::BeginMap;
  for (auto it = flows.begin(); it != flows.end(); ++it) {
    if (it->first.as<std::string>() == set) continue;
    y << YAML::Key << it->first << YAML::Value << it->second;
  }
  y << YAML::Key << set << YAML::Value;
  emit(y, old);
  y << YAML::EndMap << YAML::EndMap;
  write_file_atomically(m.manifest_path, head + y.c_str() + "\n");
}

}  // namespace qavatar_core
