// Test helper: runs the built `lpv` program (LPV_CLI_PATH) through the shell
// and captures its exit status, standard output and standard error. Each test
// runs in its own process, possibly in parallel with others, so scratch files
// carry the process id.
#ifndef LPV_TESTS_SUPPORT_CLI_RUNNER_H_
#define LPV_TESTS_SUPPORT_CLI_RUNNER_H_

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace lpv::testing_support {

struct CliResult {
  int status = -1;  ///< exit status, -1 when the program did not exit normally
  std::string out;
  std::string err;
};

inline std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// Writes `text` to `path` (replacing it); fails the test when it cannot.
inline void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

/// Path of a file under problems/ of the source tree.
inline std::string ProblemPath(const std::string& name) {
  return std::string(LPV_SOURCE_DIR) + "/problems/" + name;
}

/// A scratch path unique to this test process: TempDir()/lpv_<pid>_<name>.
inline std::string ScratchPath(const std::string& name) {
  return ::testing::TempDir() + "lpv_" + std::to_string(::getpid()) + "_" + name;
}

/// Runs `lpv <arguments>`; `arguments` is passed through the shell as written
/// (quote paths that need it).
inline CliResult RunLpv(const std::string& arguments) {
  const std::string out_path = ScratchPath("stdout.txt");
  const std::string err_path = ScratchPath("stderr.txt");
  const std::string command =
      "'" + std::string(LPV_CLI_PATH) + "' " + arguments + " >'" + out_path + "' 2>'" + err_path + "'";
  CliResult result;
  const int raw = std::system(command.c_str());
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  result.out = ReadTextFile(out_path);
  result.err = ReadTextFile(err_path);
  std::remove(out_path.c_str());
  std::remove(err_path.c_str());
  return result;
}

}  // namespace lpv::testing_support

#endif  // LPV_TESTS_SUPPORT_CLI_RUNNER_H_
