#pragma once
// A check of OBJ files (and the MTL files they name) that runs before PCL's
// OBJReader reads a mesh (loadMesh; point clouds have their own reader,
// obj_reader.cpp). PCL 1.13 indexes each line's words without counting
// them: a line of white space alone (the blank line of a CRLF file) or a
// vertex or normal line of fewer than three numbers is undefined behaviour
// (SIGSEGV, bad frees); a 'v' and a tab is read but not counted, so
// written past its cloud; its material reader opens any file an mtllib
// line names (a FIFO blocked it for good) and writes colours into
// materials never declared ('Kd' before 'newmtl': SIGSEGV). Throws
// pbpr::Error naming the file and the line.

#include <string>

namespace pbpr::io {

void checkObjFile(const std::string& path);

}  // namespace pbpr::io
