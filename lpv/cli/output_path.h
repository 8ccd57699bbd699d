// Checks of output paths before a command starts its work (issue 24 item 5):
// a run of minutes must not end in "cannot be written". Each check does what
// the later write needs (the directory exists and is writable; an existing
// file is a regular, writable file; an evidence directory is absent or
// empty) without creating or changing anything.
#ifndef LPV_CLI_OUTPUT_PATH_H_
#define LPV_CLI_OUTPUT_PATH_H_

#include <string>

namespace lpv::cli {

/// A file the command will write. Throws InputError (source `path`, field
/// `option`) naming what is wrong: an empty path, a missing or non-directory
/// parent, a parent that is not writable, a path that is a directory, or an
/// existing file that is not writable.
void CheckOutputPath(const std::string& path, const std::string& option);

/// A directory the command will create and fill (an evidence package): it
/// must not exist, or be an empty directory; its parent must exist and be
/// writable. Throws InputError otherwise.
void CheckOutputDirectory(const std::string& path, const std::string& option);

}  // namespace lpv::cli

#endif  // LPV_CLI_OUTPUT_PATH_H_
