#include "lpv/cli/output_path.h"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <system_error>

#include "lpv/core/error.h"

namespace lpv::cli {

namespace {

namespace fs = std::filesystem;

// The directory that will hold `path` ("." for a bare file name).
fs::path ParentOf(const fs::path& path) {
  const fs::path parent = path.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

void CheckParent(const fs::path& path, const std::string& option) {
  std::error_code ec;
  const fs::path parent = ParentOf(path);
  const fs::file_status status = fs::status(parent, ec);
  if (status.type() == fs::file_type::not_found) {
    ThrowInputError(path.string(), option, "cannot be written: the directory " + parent.string() + " does not exist");
  }
  if (status.type() != fs::file_type::directory) {
    ThrowInputError(path.string(), option, "cannot be written: " + parent.string() + " is not a directory");
  }
  if (::access(parent.c_str(), W_OK | X_OK) != 0) {
    ThrowInputError(path.string(), option, "cannot be written: the directory " + parent.string() + " is not writable");
  }
}

}  // namespace

void CheckOutputPath(const std::string& path, const std::string& option) {
  if (path.empty()) ThrowInputError("command line", option, "an empty path cannot be written");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::directory) {
    ThrowInputError(path, option, "cannot be written: it is a directory");
  }
  if (status.type() != fs::file_type::not_found) {
    if (::access(path.c_str(), W_OK) != 0) ThrowInputError(path, option, "cannot be written: the file is not writable");
    return;
  }
  CheckParent(path, option);
}

void CheckOutputDirectory(const std::string& path, const std::string& option) {
  if (path.empty()) ThrowInputError("command line", option, "an empty path cannot be written");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) {
    // The package's directory is created with its missing parents: the
    // nearest existing ancestor must be a writable directory.
    fs::path ancestor = fs::absolute(fs::path(path), ec).parent_path();
    while (!ancestor.empty() && fs::status(ancestor, ec).type() == fs::file_type::not_found) {
      ancestor = ancestor.parent_path();
    }
    if (ancestor.empty() || !fs::is_directory(ancestor, ec) || ::access(ancestor.c_str(), W_OK | X_OK) != 0) {
      ThrowInputError(path, option, "cannot be created: " + ancestor.string() + " is not a writable directory");
    }
    return;
  }
  if (status.type() != fs::file_type::directory || !fs::is_empty(path, ec)) {
    ThrowInputError(path, option, "exists and is not an empty directory (an evidence package is never overwritten)");
  }
  if (::access(path.c_str(), W_OK | X_OK) != 0) ThrowInputError(path, option, "cannot be written: not writable");
}

void CheckOutputOptions(const ParsedOptions& parsed, std::initializer_list<const char*> files,
                        std::initializer_list<const char*> directories) {
  for (const char* option : files) {
    if (auto path = parsed.Text(option)) CheckOutputPath(*path, option);
  }
  for (const char* option : directories) {
    if (auto path = parsed.Text(option)) CheckOutputDirectory(*path, option);
  }
}

ProgressSink StderrProgress(const ParsedOptions& parsed, const std::string& command) {
  if (parsed.Flag("--quiet")) return {};
  return [command](const std::string& line) { std::cerr << "lpv " << command << ": " << line << std::endl; };
}

}  // namespace lpv::cli
