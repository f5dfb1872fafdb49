#pragma once

// One table per config struct: each field's parameter name, its member, its range or choices
// and its description. The table declares the parameters (the defaults: a default-constructed
// config), reads them back into a config, and validates a config built in code with the same
// ranges, so that the struct, its declaration, its reading and its validation cannot disagree.
// The resolved values go to YAML through Parameters::to_yaml (a run directory's config.yaml).
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"

namespace qavatar_msgs {

template <typename Config>
class ConfigTable {
 public:
  // `what` names the config in the errors of validate() ("SAC config").
  explicit ConfigTable(std::string what) : what_(std::move(what)) {}

  // A number (an integer or a floating-point member) in [min, max], inclusive.
  template <typename T>
  ConfigTable& range(std::string name, T Config::*member, double min, double max,
                     std::string description) {
    static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>);
    using Stored = std::conditional_t<std::is_integral_v<T>, int64_t, double>;
    return add(
        std::move(name),
        [=, description = std::move(description)](Parameters& p, const std::string& key,
                                                  const Config& d) {
          p.declare_range(key, static_cast<Stored>(d.*member), min, max, description);
        },
        [=](const Parameters& p, const std::string& key, Config& c) {
          c.*member = static_cast<T>(p.get<Stored>(key));
        },
        [=](const Config& c) { return out_of(static_cast<double>(c.*member), min, max); });
  }
  ConfigTable& flag(std::string name, bool Config::*member, std::string description) {
    return plain(std::move(name), member, std::move(description),
                 [](const Config&) { return std::string(); });
  }
  // A string; `required`: it must not be empty.
  ConfigTable& text(std::string name, std::string Config::*member, std::string description,
                    bool required = true) {
    return plain(std::move(name), member, std::move(description), [=](const Config& c) {
      return required && (c.*member).empty() ? std::string("is empty") : std::string();
    });
  }
  // An enum member named by strings (the first name is listed first in --help).
  template <typename E>
  ConfigTable& names(std::string name, E Config::*member,
                     std::vector<std::pair<std::string, E>> named, std::string description) {
    std::vector<std::string> choices;
    for (const auto& [n, v] : named) choices.push_back(n);
    auto name_of = [named](E v) {
      for (const auto& [n, e] : named)
        if (e == v) return n;
      return std::string();
    };
    return add(
        std::move(name),
        [=, description = std::move(description)](Parameters& p, const std::string& key,
                                                  const Config& d) {
          p.declare_choice(key, name_of(d.*member), choices, description);
        },
        [=](const Parameters& p, const std::string& key, Config& c) {
          const std::string v = p.get<std::string>(key);
          for (const auto& [n, e] : named)
            if (n == v) c.*member = e;
        },
        [=](const Config& c) {
          return name_of(c.*member).empty() ? std::string("has a value without a name")
                                            : std::string();
        });
  }
  // One of `choices` (asked for when used: a registry may fill them).
  ConfigTable& choice(std::string name, std::string Config::*member,
                      std::function<std::vector<std::string>()> choices, std::string description) {
    return add(
        std::move(name),
        [=, description = std::move(description)](Parameters& p, const std::string& key,
                                                  const Config& d) {
          p.declare_choice(key, d.*member, choices(), description);
        },
        [=](const Parameters& p, const std::string& key, Config& c) {
          c.*member = p.get<std::string>(key);
        },
        [=](const Config& c) {
          std::string listed;
          for (const std::string& v : choices()) {
            if (v == c.*member) return std::string();
            listed += (listed.empty() ? "" : ", ") + v;
          }
          return "= '" + c.*member + "' is not one of " + listed;
        });
  }
  // A non-empty list of integers, each in [min, max].
  ConfigTable& list(std::string name, std::vector<int64_t> Config::*member, double min, double max,
                    std::string description) {
    return plain(std::move(name), member, std::move(description), [=](const Config& c) {
      if ((c.*member).empty()) return std::string("is empty");
      for (int64_t v : c.*member) {
        const std::string why = out_of(static_cast<double>(v), min, max);
        if (!why.empty()) return "entry " + why.substr(2);
      }
      return std::string();
    });
  }

  // A list of strings; `required`: it must not be empty.
  ConfigTable& strings(std::string name, std::vector<std::string> Config::*member,
                       std::string description, bool required = true) {
    return plain(std::move(name), member, std::move(description), [=](const Config& c) {
      return required && (c.*member).empty() ? std::string("is empty") : std::string();
    });
  }

  // Declares `<prefix><name>` for every field, with the defaults of Config{}.
  void declare(Parameters& p, const std::string& prefix) const {
    const Config defaults{};
    for (const Field& f : fields_) f.declare(p, prefix + f.name, defaults);
  }
  // Reads every field into `c` (the fields not in the table keep their values); ConfigError
  // naming the parameter and where its value came from when one is invalid.
  Config read(const Parameters& p, const std::string& prefix, Config c = {}) const {
    for (const Field& f : fields_) {
      const std::string key = prefix + f.name;
      f.read(p, key, c);
      const std::string why = f.problem(c);
      if (!why.empty()) throw ConfigError(p.source(key) + ": parameter '" + key + "' " + why);
    }
    return c;
  }
  // ConfigError naming the first invalid field ("SAC config: tau = 0 is not in [1e-09, 1]").
  void validate(const Config& c) const {
    for (const Field& f : fields_) {
      const std::string why = f.problem(c);
      if (!why.empty()) throw ConfigError(what_ + ": " + f.name + " " + why);
    }
  }

 private:
  struct Field {
    std::string name;
    std::function<void(Parameters&, const std::string&, const Config&)> declare;
    std::function<void(const Parameters&, const std::string&, Config&)> read;
    std::function<std::string(const Config&)> problem;  // "" when the value is valid
  };

  // A field declared without a range and read as its own type.
  template <typename T, typename P>
  ConfigTable& plain(std::string name, T Config::*member, std::string description, P problem) {
    return add(
        std::move(name),
        [=, description = std::move(description)](Parameters& p, const std::string& key,
                                                  const Config& d) {
          p.declare(key, d.*member, description);
        },
        [=](const Parameters& p, const std::string& key, Config& c) { c.*member = p.get<T>(key); },
        std::move(problem));
  }

  template <typename D, typename R, typename P>
  ConfigTable& add(std::string name, D declare, R read, P problem) {
    fields_.push_back({std::move(name), std::move(declare), std::move(read), std::move(problem)});
    return *this;
  }

  static std::string out_of(double v, double min, double max) {
    if (std::isfinite(v) && v >= min && v <= max) return "";
    auto num = [](double x) {
      std::ostringstream out;
      out << x;
      return out.str();
    };
    return "= " + num(v) + " is not in [" + num(min) + ", " + num(max) + "]";
  }

  std::string what_;
  std::vector<Field> fields_;
};

}  // namespace qavatar_msgs
