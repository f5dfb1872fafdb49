#include "qavatar_sim/scene.hpp"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "qavatar_msgs/errors.hpp"

#ifndef QAVATAR_SIM_MODELS_DIR
#define QAVATAR_SIM_MODELS_DIR ""
#endif

namespace qavatar_sim {
namespace {

constexpr int kMaxIncludeDepth = 8;

std::string read_file(const std::string& path, const std::string& included_from) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw qavatar_msgs::ConfigError(
        "MJCF file '" + path + "' not found" +
        (included_from.empty() ? "" : " (included from '" + included_from + "')"));
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string strip_comments(const std::string& text, const std::string& file) {
  std::string out;
  size_t pos = 0;
  while (true) {
    const size_t open = text.find("<!--", pos);
    if (open == std::string::npos) break;
    const size_t close = text.find("-->", open + 4);
    if (close == std::string::npos) {
      throw qavatar_msgs::ConfigError("MJCF file '" + file + "': unterminated comment");
    }
    out.append(text, pos, open - pos);
    pos = close + 3;
  }
  out.append(text, pos, std::string::npos);
  return out;
}

std::string substitute(const std::string& text, const std::map<std::string, std::string>& vars,
                       const std::string& file) {
  std::string out;
  size_t pos = 0;
  while (true) {
    const size_t open = text.find("${", pos);
    if (open == std::string::npos) break;
    const size_t close = text.find('}', open);
    if (close == std::string::npos) {
      throw qavatar_msgs::ConfigError("MJCF file '" + file + "': unterminated ${ variable");
    }
    const std::string name = text.substr(open + 2, close - open - 2);
    const auto it = vars.find(name);
    if (it == vars.end()) {
      throw qavatar_msgs::ConfigError("MJCF file '" + file + "': unknown variable ${" + name + "}");
    }
    out.append(text, pos, open - pos);
    out += it->second;
    pos = close + 1;
  }
  out.append(text, pos, std::string::npos);
  return out;
}

// Drops the XML declaration and the <mujoco ...> / </mujoco> root of an included document.
std::string strip_root(const std::string& text, const std::string& file) {
  std::string s = text;
  const size_t decl = s.find("<?xml");
  if (decl != std::string::npos) {
    const size_t end = s.find("?>", decl);
    if (end == std::string::npos)
      throw qavatar_msgs::ConfigError("MJCF file '" + file + "': bad XML declaration");
    s.erase(decl, end + 2 - decl);
  }
  const size_t open = s.find("<mujoco");
  const size_t open_end = open == std::string::npos ? open : s.find('>', open);
  const size_t close = s.rfind("</mujoco>");
  if (open == std::string::npos || open_end == std::string::npos || close == std::string::npos ||
      close < open_end) {
    throw qavatar_msgs::ConfigError("MJCF file '" + file + "': expected a <mujoco> root element");
  }
  return s.substr(open_end + 1, close - open_end - 1);
}

std::string expand(const std::string& dir, const std::string& file,
                   const std::map<std::string, std::string>& vars, int depth, bool is_root,
                   const std::string& included_from) {
  if (depth > kMaxIncludeDepth) {
    throw qavatar_msgs::ConfigError("MJCF file '" + file + "': includes nested deeper than " +
                                    std::to_string(kMaxIncludeDepth));
  }
  const std::string path = dir + "/" + file;
  std::string text = substitute(strip_comments(read_file(path, included_from), path), vars, path);
  if (!is_root) text = strip_root(text, path);
  std::string out;
  size_t pos = 0;
  while (true) {
    const size_t open = text.find("<include", pos);
    if (open == std::string::npos) break;
    const size_t close = text.find("/>", open);
    if (close == std::string::npos)
      throw qavatar_msgs::ConfigError("MJCF file '" + path + "': unterminated <include");
    const std::string tag = text.substr(open, close - open);
    const size_t attr = tag.find("file=\"");
    if (attr == std::string::npos)
      throw qavatar_msgs::ConfigError("MJCF file '" + path + "': <include> without file=");
    const size_t end = tag.find('"', attr + 6);
    if (end == std::string::npos)
      throw qavatar_msgs::ConfigError("MJCF file '" + path + "': bad <include> tag");
    const std::string child = tag.substr(attr + 6, end - attr - 6);
    out.append(text, pos, open - pos);
    out += expand(dir, child, vars, depth + 1, false, path);
    pos = close + 2;
  }
  out.append(text, pos, std::string::npos);
  return out;
}

}  // namespace

std::string default_models_dir() {
  if (const char* env = std::getenv("QAVATAR_SIM_MODELS"); env != nullptr && *env != '\0')
    return env;
  return QAVATAR_SIM_MODELS_DIR;
}

std::string expand_scene(const std::string& models_dir, const std::string& file,
                         const std::map<std::string, std::string>& variables) {
  return expand(models_dir, file, variables, 0, true, "");
}

ModelPtr load_scene(const std::string& models_dir, const std::string& file,
                    const std::map<std::string, std::string>& variables) {
  const std::string text = expand_scene(models_dir, file, variables);
  // mjVFS holds 2000 names inline (~2 MB): keep it on the heap.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* kVirtualName = "qavatar_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kVirtualName, static_cast<int>(text.size())) != 0) {
    throw qavatar_msgs::ConfigError("cannot create the in-memory file for '" + file + "'");
  }
  const int index = mj_findFileVFS(vfs.get(), kVirtualName);
  std::memcpy(vfs->filedata[index], text.data(), text.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(kVirtualName, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) {
    throw qavatar_msgs::ConfigError("invalid MJCF in scene '" + models_dir + "/" + file +
                                    "': " + error);
  }
  return ModelPtr(m);
}

}  // namespace qavatar_sim
