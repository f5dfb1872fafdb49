// Small text helpers shared by the verbs and nodes (header-only, part of qavatar_msgs::base).
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace qavatar_msgs {

// "a,b,,c" -> {"a", "b", "c"}: the items of a comma-separated list, empty ones dropped (list
// parameters such as a learner's sources, and --only patterns).
inline std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// "&lt;" etc. for text inside XML, HTML or SVG (attribute values in double quotes included).
inline std::string escape_xml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace qavatar_msgs
