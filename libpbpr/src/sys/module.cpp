// Loading the library's modules (sys/module.h): dlopen beside libpbpr.
#include <dlfcn.h>
#include <pbpr/error.h>
#include <pbpr/version.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

#include "sys/module.h"

namespace pbpr::sys {

std::string moduleFolder() {
  // The file this function's code came from: libpbpr.so, wherever it is.
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&moduleFolder), &info) == 0 || info.dli_fname == nullptr)
    throw Error("libpbpr: cannot find the file it was loaded from (dladdr failed)");
  return (std::filesystem::path(info.dli_fname).parent_path() / "pbpr").string();
}

namespace {

const void* load(const char* name, const char* entry, const char* what) {
  const std::string file = moduleFolder() + "/libpbpr_" + name + ".so";
  const std::string problem = std::string("libpbpr: cannot load its ") + what + " module " + file;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw Error(problem + ": no such file (the installation is incomplete)");
  // RTLD_LOCAL: the module's own libraries stay out of the global scope.
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) throw Error(problem + ": " + dlerror());
  using Entry = const void* (*)();
  auto get = reinterpret_cast<Entry>(dlsym(handle, entry));
  if (get == nullptr) throw Error(problem + ": it has no " + entry + " (not a libpbpr module)");
  const void* table = get();
  const char* version = static_cast<const ModuleHeader*>(table)->version;
  if (version == nullptr || std::strcmp(version, kVersionString) != 0) {
    throw Error(problem + ": it is from libpbpr " + (version ? version : "?") + ", this is " +
                kVersionString);
  }
  return table;  // never unloaded: its code may be on a stack until exit
}

}  // namespace

const void* moduleTable(const char* name, const char* entry, const char* what) {
  static std::mutex mutex;
  static std::map<std::string, const void*> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  const void*& table = loaded[name];
  if (table == nullptr) table = load(name, entry, what);
  return table;
}

}  // namespace pbpr::sys
