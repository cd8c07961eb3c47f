// Every way a start-up file can be wrong, for each of the three the loaders
// read (the robot sidecar, the URDF it names, the solver configuration): a
// directory, a FIFO, an unreadable file, an empty one, one larger than the
// limit, a path that is not UTF-8. Each fails with an error naming the file
// (printably), element "file", and what is wrong; none throws or hangs.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hrik/loader/model_loader.h"
#include "hrik/loader/solver_config.h"

namespace hrik {
namespace {

namespace fs = std::filesystem;

enum class Kind { kSidecar, kUrdf, kSolverConfig };

std::string kindName(Kind k) {
  return k == Kind::kSidecar ? "sidecar" : k == Kind::kUrdf ? "urdf" : "solver_config";
}

class LoaderFiles : public ::testing::TestWithParam<Kind> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hrik_loader_files_" + std::to_string(::getpid()) + "_" + kindName(GetParam()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A valid model to start from: the shipped lwr, copied.
    fs::copy_file(fs::path(HRIK_MODEL_DIR) / "lwr.urdf", dir_ / "lwr.urdf");
    fs::copy_file(fs::path(HRIK_MODEL_DIR) / "lwr.yaml", dir_ / "lwr.yaml");
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::all, fs::perm_options::add);
    fs::remove_all(dir_);
  }

  // pointing.yaml: the lwr sidecar naming `urdf` (absolute: a relative one
  // resolves against the sidecar).
  void writeSidecarNaming(const fs::path& urdf) const {
    std::ifstream in(dir_ / "lwr.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    const std::string key = "urdf: lwr.urdf";
    const auto at = yaml.find(key);
    EXPECT_NE(at, std::string::npos);
    yaml.replace(at, key.size(), "urdf: \"" + urdf.string() + "\"");
    std::ofstream(dir_ / "pointing.yaml") << yaml;
    fs::permissions(dir_ / "pointing.yaml", fs::perms::all, fs::perm_options::add);
  }

  // Makes `bad` the file of this kind and loads; the error of the load.
  LoadError loadWith(const fs::path& bad) {
    LoadError error;
    switch (GetParam()) {
      case Kind::kSidecar:
        EXPECT_FALSE(loadModel(bad.string(), &error));
        break;
      case Kind::kUrdf:
        writeSidecarNaming(bad);
        EXPECT_FALSE(loadModel((dir_ / "pointing.yaml").string(), &error));
        break;
      case Kind::kSolverConfig: {
        SolverConfig c;
        EXPECT_FALSE(loadSolverConfig(bad.string(), &c, &error));
        break;
      }
    }
    return error;
  }
  void expectError(const fs::path& bad, const std::string& message, const std::string& shown_file = "") {
    const LoadError e = loadWith(bad);
    EXPECT_EQ(e.file, shown_file.empty() ? bad.string() : shown_file) << e.what();
    EXPECT_EQ(e.element, "file") << e.what();
    EXPECT_NE(e.message.find(message), std::string::npos) << "'" << message << "' not in: " << e.what();
  }

  fs::path dir_;
};

TEST_P(LoaderFiles, TheValidFilesLoad) {
  LoadError error;
  ASSERT_TRUE(loadModel((dir_ / "lwr.yaml").string(), &error)) << error.what();
  SolverConfig c;
  ASSERT_TRUE(loadSolverConfig(std::string(HRIK_MODEL_DIR) + "/solver.yaml", &c, &error)) << error.what();
}

TEST_P(LoaderFiles, ADirectory) {
  fs::create_directories(dir_ / "a_directory");
  expectError(dir_ / "a_directory", "is a directory");
}

TEST_P(LoaderFiles, AFifoIsNotReadAndDoesNotHang) {
  ASSERT_EQ(::mkfifo((dir_ / "a_fifo").c_str(), 0600), 0);
  expectError(dir_ / "a_fifo", "is not a regular file");
}

TEST_P(LoaderFiles, AnEmptyFile) {
  std::ofstream(dir_ / "empty");
  expectError(dir_ / "empty", "is empty");
}

TEST_P(LoaderFiles, AFileLargerThanTheLimit) {
  const fs::path big = dir_ / "big";
  std::ofstream(big) << "x";
  fs::resize_file(big, 17 * 1024 * 1024);  // sparse: no 17 MB written
  expectError(big, "more than the limit");
}

TEST_P(LoaderFiles, APathThatIsNotUtf8) {
  const fs::path bad = dir_ / "robot\xff\xfe.yaml";
  fs::copy_file(dir_ / (GetParam() == Kind::kUrdf ? "lwr.urdf" : "lwr.yaml"), bad);
  expectError(bad, "not valid UTF-8", (dir_ / "robot\\xFF\\xFE.yaml").string());
  // Missing, and not UTF-8: named printably too.
  expectError(dir_ / "absent\xc3.yaml", "not valid UTF-8", (dir_ / "absent\\xC3.yaml").string());
}

TEST_P(LoaderFiles, AMissingFile) { expectError(dir_ / "absent", "cannot open"); }

// chmod 000 does not stop root: as root, the load runs in a child that gave
// up root first (it reports through its exit code).
TEST_P(LoaderFiles, AnUnreadableFile) {
  const fs::path locked = dir_ / "locked";
  fs::copy_file(dir_ / (GetParam() == Kind::kUrdf ? "lwr.urdf" : "lwr.yaml"), locked);
  fs::permissions(locked, fs::perms::none);
  if (::geteuid() != 0) {
    expectError(locked, "Permission denied");
    return;
  }
  // nobody must reach the directory to be refused by the file's own mode.
  fs::permissions(dir_, fs::perms::all, fs::perm_options::add);
  fs::permissions(dir_ / "lwr.yaml", fs::perms::all, fs::perm_options::add);
  fs::permissions(dir_ / "lwr.urdf", fs::perms::all, fs::perm_options::add);
  if (GetParam() == Kind::kUrdf) writeSidecarNaming(locked);
  const pid_t pid = fork();
  if (pid == 0) {
    if (setgid(65534) != 0 || setuid(65534) != 0) _exit(3);
    LoadError e;
    bool failed = false;
    if (GetParam() == Kind::kSolverConfig) {
      SolverConfig c;
      failed = !loadSolverConfig(locked.string(), &c, &e);
    } else {
      failed = !loadModel((dir_ / (GetParam() == Kind::kUrdf ? "pointing.yaml" : "locked")).string(), &e);
    }
    _exit(failed && e.file == locked.string() && e.element == "file" &&
                  e.message.find("Permission denied") != std::string::npos
              ? 0
              : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_NE(WEXITSTATUS(status), 3) << "could not become nobody (uid 65534)";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "as nobody: not refused with 'Permission denied' naming " << locked;
}

INSTANTIATE_TEST_SUITE_P(EveryFile, LoaderFiles, ::testing::Values(Kind::kSidecar, Kind::kUrdf, Kind::kSolverConfig),
                         [](const auto& info) { return kindName(info.param); });

}  // namespace
}  // namespace hrik
