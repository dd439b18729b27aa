// Whole-file helpers shared by the ifile/ofile types (stdlib/file_types.cpp) and the
// "utils/os" convenience functions readText/writeText. Failures raise tgIOError with the
// same wording the file types use: `cannot open "x.txt" for reading: No such file or directory`.
#pragma once
#include <string>

namespace tg::fileio {

// `what` prefixes messages ("os::readText"); nullptr or "" for none.
std::string readText(const std::string& path, const char* what);
void writeText(const std::string& path, const std::string& text, const char* what);

}  // namespace tg::fileio
