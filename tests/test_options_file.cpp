// An options file (tools::Options::optionsFile, hrikd --options-file): it sets
// what it says, the command line overrides it wherever the file option stands
// on it, and every error names the file, the line and the option, exit 2.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "options.h"

namespace hrik::tools {
namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "hrik_options_file_" + name + ".conf";
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// `text` as a regular expression that matches it literally (EXPECT_EXIT's stderr check).
std::string literally(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (std::string(".[]()*+?{}|^$\\").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

struct Parsed {
  std::string model = "default.yaml";
  std::string url = "udpm://default";
  int priority = 80;
  double period = 1.0;
  bool demo = false;
};

Parsed parse(std::vector<std::string> args) {
  Parsed out;
  Options p("tool", "usage\n");
  p.optionsFile("--options-file");
  p.text("--model", &out.model);
  p.text("--lcm-url", &out.url);
  p.integer("--loop-priority", &out.priority, 0, 99);
  p.number("--print-period", &out.period, 0, 100);
  p.flag("--demo", &out.demo);
  args.insert(args.begin(), "tool");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  p.parse(static_cast<int>(argv.size()), argv.data());
  return out;
}

TEST(OptionsFile, SetsWhatItSaysWithCommentsBlankLinesSpacesAndCrlf) {
  const std::string f = writeFile("good",
                                  "# the service's options\n\n  model =  /usr/share/a model.yaml  \r\n"
                                  "lcm-url = udpm://239.255.76.67:7667?ttl=0\n\tloop-priority=42\ndemo\n"
                                  "print-period = 60");  // no final newline
  const Parsed p = parse({"--options-file", f});
  EXPECT_EQ(p.model, "/usr/share/a model.yaml");
  EXPECT_EQ(p.url, "udpm://239.255.76.67:7667?ttl=0");  // only the first '=' splits
  EXPECT_EQ(p.priority, 42);
  EXPECT_EQ(p.period, 60);
  EXPECT_TRUE(p.demo);
}

TEST(OptionsFile, TheCommandLineOverridesItBeforeOrAfterTheFileOption) {
  const std::string f = writeFile("override", "model = file.yaml\nloop-priority = 42\n");
  Parsed p = parse({"--loop-priority", "0", "--options-file", f});
  EXPECT_EQ(p.priority, 0);
  EXPECT_EQ(p.model, "file.yaml");
  p = parse({"--options-file", f, "--model", "cli.yaml"});
  EXPECT_EQ(p.model, "cli.yaml");
  EXPECT_EQ(p.priority, 42);
  EXPECT_EQ(p.url, "udpm://default");  // what neither gives keeps its default
}

TEST(OptionsFile, TheLastFileOptionIsTheOneRead) {
  const std::string a = writeFile("first", "model = a.yaml\n");
  const std::string b = writeFile("second", "model = b.yaml\n");
  EXPECT_EQ(parse({"--options-file", a, "--options-file", b}).model, "b.yaml");
}

// Each bad line: exit 2, "tool: FILE: line N (name): what".
void expectFileError(const std::string& name, const std::string& text, const std::string& message) {
  const std::string f = writeFile(name, text);
  EXPECT_EXIT(parse({"--options-file", f}), testing::ExitedWithCode(2), literally("tool: " + f + ": " + message))
      << text;
}

TEST(OptionsFile, EveryErrorNamesTheFileTheLineAndTheOption) {
  expectFileError("range", "# c\nloop-priority = 100\n", "line 2 (loop-priority): '100' is not a whole number in [0, 99]");
  expectFileError("number", "print-period = soon\n", "line 1 (print-period): 'soon' is not a number in [0, 100]");
  expectFileError("unknown", "\n\nmodle = a.yaml\n", "line 3 (modle): not an option of tool");
  expectFileError("dashes", "--model = a.yaml\n", "line 1 (--model): not an option of tool");
  expectFileError("no_name", "= a.yaml\n", "line 1 (no name): not an option of tool");
  expectFileError("itself", "options-file = other.conf\n", "line 1 (options-file): not an option of tool");
  expectFileError("no_value", "model\n", "line 1 (model): needs a value (model = value)");
  expectFileError("flag_value", "demo = true\n", "line 1 (demo): a flag: takes no value");
  expectFileError("twice", "model = a.yaml\n# c\nmodel = b.yaml\n", "line 3 (model): given twice, first on line 1");
}

TEST(OptionsFile, AFileThatCannotBeReadIsNamed) {
  const std::string missing = testing::TempDir() + "hrik_options_file_absent.conf";
  EXPECT_EXIT(parse({"--options-file", missing}), testing::ExitedWithCode(2), literally(missing));
  const std::string empty = writeFile("empty", "");
  EXPECT_EXIT(parse({"--options-file", empty}), testing::ExitedWithCode(2), literally(empty));
  EXPECT_EXIT(parse({"--options-file"}), testing::ExitedWithCode(2), literally("--options-file needs a value"));
}

TEST(OptionsFile, OnlyCommentsSetNothing) {
  const std::string f = writeFile("comments", "# nothing here\n\n");
  const Parsed p = parse({"--options-file", f});
  EXPECT_EQ(p.model, "default.yaml");
  EXPECT_EQ(p.priority, 80);
}

TEST(OptionValues, AListSplitsAtEveryComma) {
  EXPECT_EQ(splitList("a,bc,d"), (std::vector<std::string>{"a", "bc", "d"}));
  EXPECT_EQ(splitList(""), std::vector<std::string>{""});
  EXPECT_EQ(splitList("1,"), (std::vector<std::string>{"1", ""}));
  EXPECT_EQ(splitList(",,"), (std::vector<std::string>{"", "", ""}));
}

TEST(OptionValues, ANumberListIsEveryItemANumber) {
  std::vector<double> x;
  ASSERT_TRUE(parseNumberList("1,2.5,-3e-1", &x));
  EXPECT_EQ(x, (std::vector<double>{1.0, 2.5, -0.3}));
  ASSERT_TRUE(parseNumberList("7", &x));
  EXPECT_EQ(x, std::vector<double>{7.0});
  for (const char* bad : {"", ",", "1,", ",1", "1,,2", "1,x", "1 ,2", "nan", "1,inf"}) EXPECT_FALSE(parseNumberList(bad, &x)) << bad;
}

}  // namespace
}  // namespace hrik::tools
