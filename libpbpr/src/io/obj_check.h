#pragma once
// A check of OBJ files (and the MTL files they name) that runs before PCL's
// OBJReader, which indexes each line's words without counting them: a
// vertex or normal line of fewer than three numbers ('v 0 0') read past its
// words (SIGSEGV; found by the obj fuzz target), a 'v' followed by a tab
// was skipped without a word, and its material reader opens any file an
// mtllib line names (a FIFO blocked it for good) and writes colours into
// materials never declared ('Kd' before 'newmtl': SIGSEGV). Throws
// pbpr::Error naming the file and the line.

#include <string>

namespace pbpr::io {

void checkObjFile(const std::string& path);

}  // namespace pbpr::io
