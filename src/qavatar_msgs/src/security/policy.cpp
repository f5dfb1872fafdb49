#include "qavatar_msgs/security/policy.hpp"

#include <fnmatch.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cstring>
#include <set>
#include <sstream>

#include "files.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/text.hpp"

namespace qavatar_msgs::security {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

std::string at(const std::string& file, const XMLElement* e) {
  return file + ":" + std::to_string(e->GetLineNum());
}

void load(XMLDocument& doc, const std::string& text, const std::string& file) {
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw ConfigError(file + ":" + std::to_string(doc.ErrorLineNum()) + ": malformed XML (" +
                      doc.ErrorStr() + ")");
  }
}

std::string text_of(const XMLElement* e) { return e->GetText() != nullptr ? e->GetText() : ""; }

// sros2's name resolution: absolute, private (~, under the node) or relative to the namespace.
std::string fully_qualified(const std::string& name, const std::string& ns,
                            const std::string& node) {
  if (!name.empty() && name[0] == '/') return name;
  const std::string delimited = !ns.empty() && ns.back() == '/' ? ns : ns + "/";
  if (!name.empty() && name[0] == '~') return delimited + node + name.substr(1);
  return delimited + name;
}

struct Lists {
  std::set<std::string> publish, subscribe;
};

// What one <topics>, <services> or <actions> element of a profile grants, into allow/deny.
void translate(const XMLElement* group, const std::string& ns, const std::string& node,
               const std::string& file, Lists& allow, Lists& deny) {
  const std::string kind = group->Name();
  const char* item = kind == "topics" ? "topic" : kind == "services" ? "service" : "action";
  static const std::vector<std::string> known_attributes = {"publish", "subscribe", "request",
                                                            "reply",   "call",      "execute"};
  std::vector<std::pair<std::string, Lists*>> modes;
  for (const tinyxml2::XMLAttribute* a = group->FirstAttribute(); a != nullptr; a = a->Next()) {
    const std::string attr = a->Name(), value = a->Value();
    if (std::find(known_attributes.begin(), known_attributes.end(), attr) ==
        known_attributes.end()) {
      throw ConfigError(at(file, group) + ": <" + kind + "> has no attribute '" + attr + "'");
    }
    if (value != "ALLOW" && value != "DENY") {
      throw ConfigError(at(file, group) + ": " + attr + "=\"" + value +
                        "\" is neither ALLOW nor DENY");
    }
    modes.emplace_back(attr, value == "ALLOW" ? &allow : &deny);
  }
  for (const XMLElement* e = group->FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    if (std::strcmp(e->Name(), item) != 0) {
      throw ConfigError(at(file, e) + ": <" + kind + "> holds <" + item + "> elements, not <" +
                        e->Name() + ">");
    }
    const std::string fqn = fully_qualified(text_of(e), ns, node);
    if (text_of(e).empty()) throw ConfigError(at(file, e) + ": an empty <" + item + ">");
    for (const auto& [mode, lists] : modes) {
      std::set<std::string>& pub = lists->publish;
      std::set<std::string>& sub = lists->subscribe;
      if (kind == "topics") {
        if (mode != "publish" && mode != "subscribe") {
          throw ConfigError(at(file, group) + ": <topics> takes publish and subscribe, not " +
                            mode);
        }
        (mode == "publish" ? pub : sub).insert("rt" + fqn);
      } else if (kind == "services") {
        if (mode != "request" && mode != "reply") {
          throw ConfigError(at(file, group) + ": <services> takes request and reply, not " + mode);
        }
        const bool request = mode == "request";  // a client: sends requests, takes replies
        (request ? pub : sub).insert("rq" + fqn + "Request");
        (request ? sub : pub).insert("rr" + fqn + "Reply");
      } else {
        if (mode != "call" && mode != "execute") {
          throw ConfigError(at(file, group) + ": <actions> takes call and execute, not " + mode);
        }
        const bool call = mode == "call";  // a client: requests goals, takes feedback
        for (const char* service : {"cancel_goal", "get_result", "send_goal"}) {
          (call ? pub : sub).insert("rq" + fqn + "/_action/" + service + "Request");
          (call ? sub : pub).insert("rr" + fqn + "/_action/" + service + "Reply");
        }
        for (const char* topic : {"/_action/feedback", "/_action/status"})
          (call ? sub : pub).insert("rt" + fqn + topic);
      }
    }
  }
}

const XMLElement* find_enclave(const XMLElement* policy, const std::string& file,
                               const std::string& enclave) {
  const XMLElement* enclaves = policy->FirstChildElement("enclaves");
  if (enclaves == nullptr) throw ConfigError(at(file, policy) + ": <policy> has no <enclaves>");
  for (const XMLElement* e = enclaves->FirstChildElement("enclave"); e != nullptr;
       e = e->NextSiblingElement("enclave")) {
    if (e->Attribute("path") != nullptr && e->Attribute("path") == enclave) return e;
  }
  throw ConfigError(file + ": no <enclave path=\"" + enclave + "\"> in the policy");
}

const XMLElement* policy_root(XMLDocument& doc, const std::string& path) {
  load(doc, detail::read_file(path), path);
  const XMLElement* root = doc.RootElement();
  if (root == nullptr || std::strcmp(root->Name(), "policy") != 0) {
    throw ConfigError(path + ": not an sros2 policy (its root element is not <policy>)");
  }
  return root;
}

}  // namespace

bool Grant::allows(int domain, const std::string& dds_topic, bool publish) const {
  for (const Rule& r : rules) {
    const bool in_domain = std::any_of(r.domains.begin(), r.domains.end(), [&](const auto& d) {
      return domain >= d.first && domain <= d.second;
    });
    if (!in_domain) continue;
    for (const std::string& pattern : publish ? r.publish : r.subscribe)
      if (fnmatch(pattern.c_str(), dds_topic.c_str(), 0) == 0) return r.allow;
  }
  return default_allow;
}

std::vector<std::string> policy_enclaves(const std::string& path) {
  XMLDocument doc;
  const XMLElement* root = policy_root(doc, path);
  std::vector<std::string> out;
  if (const XMLElement* enclaves = root->FirstChildElement("enclaves")) {
    for (const XMLElement* e = enclaves->FirstChildElement("enclave"); e != nullptr;
         e = e->NextSiblingElement("enclave")) {
      if (e->Attribute("path") == nullptr) {
        throw ConfigError(at(path, e) + ": <enclave> without a path attribute");
      }
      out.push_back(e->Attribute("path"));
    }
  }
  return out;
}

Grant grant_from_policy(const std::string& path, const std::string& enclave, int domain_id) {
  XMLDocument doc;
  const XMLElement* root = policy_root(doc, path);
  const XMLElement* e = find_enclave(root, path, enclave);
  Lists allow, deny;
  const XMLElement* profiles = e->FirstChildElement("profiles");
  if (profiles == nullptr) throw ConfigError(at(path, e) + ": <enclave> has no <profiles>");
  for (const XMLElement* p = profiles->FirstChildElement(); p != nullptr;
       p = p->NextSiblingElement()) {
    if (std::strcmp(p->Name(), "profile") != 0) {
      throw ConfigError(at(path, p) + ": <profiles> holds <profile> elements, not <" + p->Name() +
                        ">");
    }
    const std::string ns = p->Attribute("ns") ? p->Attribute("ns") : "/";
    const std::string node = p->Attribute("node") ? p->Attribute("node") : "";
    for (const XMLElement* g = p->FirstChildElement(); g != nullptr; g = g->NextSiblingElement()) {
      const std::string kind = g->Name();
      if (kind != "topics" && kind != "services" && kind != "actions") {
        throw ConfigError(at(path, g) +
                          ": a <profile> holds <topics>, <services> or <actions>, "
                          "not <" +
                          kind + ">");
      }
      translate(g, ns, node, path, allow, deny);
    }
  }
  Grant grant;
  grant.name = enclave;
  grant.subject_name = "CN=" + enclave;
  auto rule = [&](bool is_allow, const Lists& l) {
    if (l.publish.empty() && l.subscribe.empty()) return;
    Rule r;
    r.allow = is_allow;
    r.domains = {{domain_id, domain_id}};
    r.publish.assign(l.publish.begin(), l.publish.end());
    r.subscribe.assign(l.subscribe.begin(), l.subscribe.end());
    grant.rules.push_back(std::move(r));
  };
  rule(false, deny);  // sros2 puts what is denied first: the first matching rule decides
  rule(true, allow);
  return grant;
}

namespace {

void write_topics(std::ostringstream& out, const char* what, const std::vector<std::string>& t) {
  if (t.empty()) return;
  out << "        <" << what << ">\n          <topics>\n";
  for (const auto& topic : t) out << "            <topic>" << escape_xml(topic) << "</topic>\n";
  out << "          </topics>\n        </" << what << ">\n";
}

}  // namespace

std::string iso_utc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  return text;
}

std::time_t parse_iso_utc(const std::string& text, const std::string& where) {
  std::tm tm{};
  const char* end = strptime(text.c_str(), "%Y-%m-%dT%H:%M:%S", &tm);
  // What may follow: nothing, Z, or a zero offset (sros2 writes +00:00).
  const std::string rest = end != nullptr ? std::string(end) : "?";
  if (end == nullptr || !(rest.empty() || rest == "Z" || rest == "+00:00")) {
    throw ConfigError(where + ": '" + text + "' is not a UTC time YYYY-MM-DDTHH:MM:SS");
  }
  return timegm(&tm);
}

std::string permissions_xml(const std::vector<Grant>& grants) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_permissions.xsd\">\n"
      << "  <permissions>\n";
  for (const Grant& g : grants) {
    out << "    <grant name=\"" << escape_xml(g.name) << "\">\n"
        << "      <subject_name>" << escape_xml(g.subject_name) << "</subject_name>\n"
        << "      <validity>\n"
        << "        <not_before>" << iso_utc(g.not_before) << "</not_before>\n"
        << "        <not_after>" << iso_utc(g.not_after) << "</not_after>\n"
        << "      </validity>\n";
    for (const Rule& r : g.rules) {
      const char* tag = r.allow ? "allow_rule" : "deny_rule";
      out << "      <" << tag << ">\n        <domains>\n";
      for (const auto& [lo, hi] : r.domains) {
        if (lo == hi) {
          out << "          <id>" << lo << "</id>\n";
        } else {
          out << "          <id_range>\n            <min>" << lo << "</min>\n            <max>"
              << hi << "</max>\n          </id_range>\n";
        }
      }
      out << "        </domains>\n";
      write_topics(out, "publish", r.publish);
      write_topics(out, "subscribe", r.subscribe);
      out << "      </" << tag << ">\n";
    }
    out << "      <default>" << (g.default_allow ? "ALLOW" : "DENY") << "</default>\n"
        << "    </grant>\n";
  }
  out << "  </permissions>\n</dds>\n";
  return out.str();
}

namespace {

std::vector<std::string> topic_list(const XMLElement* rule, const char* what) {
  std::vector<std::string> out;
  for (const XMLElement* w = rule->FirstChildElement(what); w != nullptr;
       w = w->NextSiblingElement(what)) {
    for (const XMLElement* ts = w->FirstChildElement("topics"); ts != nullptr;
         ts = ts->NextSiblingElement("topics"))
      for (const XMLElement* t = ts->FirstChildElement("topic"); t != nullptr;
           t = t->NextSiblingElement("topic"))
        out.push_back(text_of(t));
  }
  return out;
}

int integer(const XMLElement* e, const std::string& source) {
  try {
    return std::stoi(text_of(e));
  } catch (const std::exception&) {
    throw ConfigError(at(source, e) + ": '" + text_of(e) + "' is not a domain id");
  }
}

Rule parse_rule(const XMLElement* e, const std::string& source) {
  Rule r;
  r.allow = std::strcmp(e->Name(), "allow_rule") == 0;
  if (const XMLElement* d = e->FirstChildElement("domains")) {
    for (const XMLElement* x = d->FirstChildElement(); x != nullptr; x = x->NextSiblingElement()) {
      if (std::strcmp(x->Name(), "id") == 0) {
        const int id = integer(x, source);
        r.domains.emplace_back(id, id);
      } else if (std::strcmp(x->Name(), "id_range") == 0) {
        const XMLElement* lo = x->FirstChildElement("min");
        const XMLElement* hi = x->FirstChildElement("max");
        if (lo == nullptr) throw ConfigError(at(source, x) + ": <id_range> without <min>");
        r.domains.emplace_back(integer(lo, source), hi ? integer(hi, source) : 232);
      }
    }
  }
  r.publish = topic_list(e, "publish");
  r.subscribe = topic_list(e, "subscribe");
  return r;
}

}  // namespace

std::vector<Grant> parse_permissions(const std::string& xml, const std::string& source) {
  XMLDocument doc;
  load(doc, xml, source);
  const XMLElement* root = doc.RootElement();
  const XMLElement* permissions = root ? root->FirstChildElement("permissions") : nullptr;
  if (permissions == nullptr) throw ConfigError(source + ": no <dds><permissions> document");
  std::vector<Grant> grants;
  for (const XMLElement* g = permissions->FirstChildElement("grant"); g != nullptr;
       g = g->NextSiblingElement("grant")) {
    Grant grant;
    grant.name = g->Attribute("name") ? g->Attribute("name") : "";
    const XMLElement* subject = g->FirstChildElement("subject_name");
    const XMLElement* validity = g->FirstChildElement("validity");
    const XMLElement* before = validity ? validity->FirstChildElement("not_before") : nullptr;
    const XMLElement* after = validity ? validity->FirstChildElement("not_after") : nullptr;
    if (subject == nullptr || before == nullptr || after == nullptr) {
      throw ConfigError(at(source, g) + ": a <grant> needs <subject_name> and <validity>");
    }
    grant.subject_name = text_of(subject);
    grant.not_before = parse_iso_utc(text_of(before), at(source, before));
    grant.not_after = parse_iso_utc(text_of(after), at(source, after));
    for (const XMLElement* r = g->FirstChildElement(); r != nullptr; r = r->NextSiblingElement()) {
      const std::string tag = r->Name();
      if (tag == "allow_rule" || tag == "deny_rule") grant.rules.push_back(parse_rule(r, source));
    }
    const XMLElement* def = g->FirstChildElement("default");
    grant.default_allow = def != nullptr && text_of(def) == "ALLOW";
    grants.push_back(std::move(grant));
  }
  return grants;
}

}  // namespace qavatar_msgs::security
