// Checks of output paths before a command starts its work (issue 24 item 5):
// a run of minutes must not end in "cannot be written". Each check does what
// the later write needs (the directory exists and is writable; an existing
// file is a regular, writable file; an evidence directory is absent or
// empty) without creating or changing anything.
#ifndef LPV_CLI_OUTPUT_PATH_H_
#define LPV_CLI_OUTPUT_PATH_H_

#include <initializer_list>
#include <string>

#include "lpv/cli/option_parser.h"
#include "lpv/core/progress.h"

namespace lpv::cli {

/// A file the command will write. Throws InputError (source `path`, field
/// `option`) naming what is wrong: an empty path, a missing or non-directory
/// parent, a parent that is not writable, a path that is a directory, or an
/// existing file that is not writable.
void CheckOutputPath(const std::string& path, const std::string& option);

/// A directory the command will create (with missing parents) and fill (an
/// evidence package): it must not exist, or be an empty directory; its
/// nearest existing ancestor must be a writable directory. Throws
/// InputError otherwise.
void CheckOutputDirectory(const std::string& path, const std::string& option);

/// CheckOutputPath for each of the `files` options and CheckOutputDirectory
/// for each of the `directories` options that `parsed` has: a command calls
/// it before it starts its work.
void CheckOutputOptions(const ParsedOptions& parsed, std::initializer_list<const char*> files,
                        std::initializer_list<const char*> directories = {});

/// The progress sink of a long command: lines on standard error prefixed by
/// "lpv <command>: ", or silent with --quiet (standard output stays the
/// report or its JSON).
ProgressSink StderrProgress(const ParsedOptions& parsed, const std::string& command);

}  // namespace lpv::cli

#endif  // LPV_CLI_OUTPUT_PATH_H_
