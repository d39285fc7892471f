#pragma once
// The parts of the library that bring the heaviest dependencies (PCL's io,
// filters and features with VTK behind them; OpenCV's image and video codecs
// with GDAL and FFmpeg behind them) are shared objects of their own, loaded
// at their first use: a program that never reads a PLY through PCL nor
// writes an image does not pay for binding ~200 libraries when it starts
// (0.3-0.4 s a process here, docs/architecture.md, "Modules").
//
// A module is libpbpr_NAME.so in the folder pbpr/ beside the libpbpr file
// that runs (build/libpbpr/pbpr/ in a build tree, LIBDIR/pbpr/ installed).
// It exports one C function, `entry`, that returns its table of functions;
// the table starts with a ModuleHeader.

#include <string>

namespace pbpr::sys {

/// The first member of every module's table: the library version the module
/// was built with, which must be the running library's.
struct ModuleHeader {
  const char* version;
};

/// The folder the modules are loaded from.
std::string moduleFolder();

/// The table of module `name`, loaded once for the process (thread-safe).
/// `what` says what the module is for, in the error: pbpr::Error naming the
/// file when it is missing, cannot be loaded, lacks `entry` or comes from
/// another version of the library.
const void* moduleTable(const char* name, const char* entry, const char* what);

/// Typed: `Table` starts with a ModuleHeader.
template <class Table>
const Table& module(const char* name, const char* entry, const char* what) {
  return *static_cast<const Table*>(moduleTable(name, entry, what));
}

}  // namespace pbpr::sys
