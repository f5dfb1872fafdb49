// One table per config: declare, read and validate from the same fields.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "qavatar_msgs/config_table.hpp"
#include "qavatar_msgs/testing/config_error.hpp"

namespace qm = qavatar_msgs;

namespace {

enum class Colour { kRed, kBlue };

struct Demo {
  double rate = 0.5;
  int steps = 10;
  bool on = true;
  std::string name = "x";
  std::string path;  // may be empty
  std::string kind = "a";
  std::vector<int64_t> widths{8, 8};
  Colour colour = Colour::kBlue;
  std::vector<std::string> tags{"t"};
};

const qm::ConfigTable<Demo>& table() {
  static const auto t = qm::ConfigTable<Demo>("demo config")
                            .range("rate", &Demo::rate, 0.0, 1.0, "a rate")
                            .range("steps", &Demo::steps, 1, 100, "steps")
                            .flag("on", &Demo::on, "a switch")
                            .text("name", &Demo::name, "a name")
                            .text("path", &Demo::path, "a path", false)
                            .choice(
                                "kind", &Demo::kind,
                                [] {
                                  return std::vector<std::string>{"a", "b"};
                                },
                                "a kind")
                            .list("widths", &Demo::widths, 1, 64, "widths")
                            .names("colour", &Demo::colour,
                                   {{"red", Colour::kRed}, {"blue", Colour::kBlue}}, "a colour")
                            .strings("tags", &Demo::tags, "tags");
  return t;
}

using qavatar_msgs::testing::config_error;

TEST(ConfigTable, TheDeclaredDefaultsAreTheStructsAndReadGivesThemBack) {
  qm::Parameters p("demo");
  table().declare(p, "d.");
  EXPECT_EQ(p.get<double>("d.rate"), 0.5);
  EXPECT_EQ(p.get<int64_t>("d.steps"), 10);
  EXPECT_EQ(p.get<std::string>("d.colour"), "blue");
  const Demo d = table().read(p, "d.");
  EXPECT_EQ(d.steps, 10);
  EXPECT_EQ(d.widths, (std::vector<int64_t>{8, 8}));
  EXPECT_EQ(d.colour, Colour::kBlue);
}

TEST(ConfigTable, EveryFieldIsReadFromItsParameter) {
  qm::Parameters p("demo");
  table().declare(p, "");
  for (const char* o : {"rate:=0.25", "steps:=7", "on:=false", "name:=y", "path:=/tmp/m", "kind:=b",
                        "widths:=[4, 16, 2]", "colour:=red", "tags:=[u, v]"})
    p.set_override(o);
  const Demo d = table().read(p, "");
  EXPECT_EQ(d.rate, 0.25);
  EXPECT_EQ(d.steps, 7);
  EXPECT_FALSE(d.on);
  EXPECT_EQ(d.name, "y");
  EXPECT_EQ(d.path, "/tmp/m");
  EXPECT_EQ(d.kind, "b");
  EXPECT_EQ(d.widths, (std::vector<int64_t>{4, 16, 2}));
  EXPECT_EQ(d.colour, Colour::kRed);
  EXPECT_EQ(d.tags, (std::vector<std::string>{"u", "v"}));
}

TEST(ConfigTable, TheDeclaredRangesAndChoicesRefuseWhatValidateRefuses) {
  qm::Parameters p("demo");
  table().declare(p, "");
  EXPECT_NE(config_error([&] { p.set_override("rate:=1.5"); }).find("rate"), std::string::npos);
  EXPECT_NE(config_error([&] { p.set_override("colour:=green"); }).find("colour"),
            std::string::npos);
  Demo d;
  d.rate = 1.5;
  EXPECT_EQ(config_error([&] { table().validate(d); }), "demo config: rate = 1.5 is not in [0, 1]");
  d = Demo{};
  d.kind = "c";
  EXPECT_EQ(config_error([&] { table().validate(d); }),
            "demo config: kind = 'c' is not one of a, b");
  d = Demo{};
  d.name.clear();
  EXPECT_EQ(config_error([&] { table().validate(d); }), "demo config: name is empty");
  d = Demo{};
  d.path.clear();
  EXPECT_EQ(config_error([&] { table().validate(d); }), "");  // a path may be empty
  d.widths = {8, 0};
  EXPECT_EQ(config_error([&] { table().validate(d); }),
            "demo config: widths entry 0 is not in [1, 64]");
  d = Demo{};
  d.tags.clear();
  EXPECT_EQ(config_error([&] { table().validate(d); }), "demo config: tags is empty");
}

// What the parameter system cannot check on assignment (a list's entries, an empty text) is
// refused by read, naming the parameter and where its value came from.
TEST(ConfigTable, ReadNamesTheParameterAndTheSourceOfABadValue) {
  qm::Parameters p("demo");
  table().declare(p, "d.");
  p.set_override("d.widths:=[8, 100]");
  EXPECT_EQ(config_error([&] { table().read(p, "d."); }),
            "-p: parameter 'd.widths' entry 100 is not in [1, 64]");
  p.set_override("d.widths:=[8]");
  p.set_override("d.name:=''");
  EXPECT_EQ(config_error([&] { table().read(p, "d."); }), "-p: parameter 'd.name' is empty");
}

}  // namespace
