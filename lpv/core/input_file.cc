#include "lpv/core/input_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "lpv/core/error.h"

namespace lpv {
namespace {

namespace fs = std::filesystem;

// A description of a non-regular file type for messages.
const char* TypeName(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::fifo:
      return "a FIFO";
    case fs::file_type::socket:
      return "a socket";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::character:
      return "a character device";
    default:
      return "not a regular file";
  }
}

}  // namespace

std::string ReadInputFile(const std::string& path, const std::string& what) {
  std::error_code status_error;
  const fs::file_status status = fs::status(path, status_error);
  if (status.type() == fs::file_type::not_found) {
    ThrowInputError(path, "",
                    "cannot open the " + what + " for reading: no such file or directory");
  }
  if (status.type() == fs::file_type::directory) {
    ThrowInputError(path, "",
                    "cannot read the " + what + ": the path is not a regular file (it is " +
                        TypeName(status.type()) + ")");
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int open_errno = errno;
    ThrowInputError(path, "",
                    "cannot open the " + what + " for reading" +
                        (open_errno != 0 ? std::string(": ") + std::strerror(open_errno) : ""));
  }
  std::ostringstream text;
  // operator<< on an empty stream buffer sets failbit on `text`; that is not
  // an error (the emptiness check below reports it).
  text << in.rdbuf();
  if (in.bad()) ThrowInputError(path, "", "error while reading the " + what);
  std::string content = text.str();
  if (content.empty()) {
    if (status.type() != fs::file_type::regular) {
      ThrowInputError(path, "",
                      "cannot read the " + what + ": the path is not a regular file (it is " +
                          TypeName(status.type()) + ") and gave no data");
    }
    ThrowInputError(path, "", "the " + what + " is empty");
  }
  return content;
}

}  // namespace lpv
