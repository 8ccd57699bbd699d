// Reading whole input files (problem files, gain tables) with errors that say
// what is wrong with the path itself: missing, a directory, unreadable or
// empty. Without these checks a directory opened as a stream reads as empty
// text, and the JSON parser then reports a misleading "unexpected end of
// input".
#ifndef LPV_CORE_INPUT_FILE_H_
#define LPV_CORE_INPUT_FILE_H_

#include <string>

namespace lpv {

/// Returns the whole content of the file at `path`. `what` names the kind of
/// file in messages ("problem file", "gain table file"). Throws InputError
/// with source `path` when the path does not exist or cannot be opened
/// ("cannot open the <what> for reading: <reason>"), is a directory or
/// another non-regular file that cannot be read ("... is not a regular file
/// (it is a directory)"), fails while being read, or is empty. Pipes and
/// character devices (e.g. /dev/stdin) are read like files.
std::string ReadInputFile(const std::string& path, const std::string& what);

}  // namespace lpv

#endif  // LPV_CORE_INPUT_FILE_H_
