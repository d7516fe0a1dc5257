#include "nmpc_sim/solvers/ipopt_module.h"

#include <dlfcn.h>
#include <limits.h>
#include <link.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstring>

#include <fmt/format.h>

#ifndef NMPC_SIM_INSTALL_LIBDIR
#define NMPC_SIM_INSTALL_LIBDIR "lib"
#endif

namespace nmpc {
namespace ipopt_module {
namespace {

constexpr const char* kFileName = "libnmpc_sim_ipopt.so";

// The real path of the ELF object that holds this code: the executable when
// the static library is linked into it, else the shared library.
std::string OwnObjectPath() {
  Dl_info info{};
  link_map* map = nullptr;
  std::string path;
  // The main program's link map has an empty name (dladdr then reports
  // argv[0]); /proc/self/exe is its file.
  if (dladdr1(reinterpret_cast<void*>(&OwnObjectPath), &info, reinterpret_cast<void**>(&map),
              RTLD_DL_LINKMAP) != 0 &&
      map && map->l_name && map->l_name[0] != '\0')
    path = map->l_name;
  if (path.empty()) {
    char buffer[PATH_MAX];
    const ssize_t n = readlink("/proc/self/exe", buffer, sizeof buffer - 1);
    if (n <= 0) return {};
    path.assign(buffer, static_cast<std::size_t>(n));
  }
  char resolved[PATH_MAX];
  if (realpath(path.c_str(), resolved) == nullptr) return {};
  return resolved;
}

std::string DirectoryOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::vector<std::string> Candidates() {
  if (const char* explicit_path = std::getenv("NMPC_SIM_IPOPT_MODULE");
      explicit_path && *explicit_path)
    return {explicit_path};
  std::vector<std::string> paths;
  const std::string object = OwnObjectPath();
  if (!object.empty()) {
    const std::string dir = DirectoryOf(object);
    paths.push_back(DirectoryOf(dir) + "/" NMPC_SIM_INSTALL_LIBDIR "/nmpc_sim/" + kFileName);
    paths.push_back(dir + "/nmpc_sim/" + kFileName);
  }
#ifdef NMPC_SIM_IPOPT_MODULE_BUILD_PATH
  paths.push_back(NMPC_SIM_IPOPT_MODULE_BUILD_PATH);
#endif
#ifdef NMPC_SIM_IPOPT_MODULE_INSTALL_PATH
  paths.push_back(NMPC_SIM_IPOPT_MODULE_INSTALL_PATH);
#endif
  return paths;
}

struct Loaded {
  const Api* api = nullptr;
  std::string error;
};

// Loads the first candidate that exists; a candidate that exists but does
// not load (or is from another build) is an error, not skipped: the file
// found first is the one meant.
Loaded LoadOnce() {
  Loaded loaded;
  std::string tried;
  for (const std::string& path : Candidates()) {
    tried += (tried.empty() ? "" : ", ") + path;
    if (access(path.c_str(), F_OK) != 0) continue;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      loaded.error = fmt::format("cannot load the Ipopt module {}: {}", path,
                                 why ? why : "unknown dlopen error");
      return loaded;
    }
    using Entry = const Api* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, kEntryPoint));
    const Api* api = entry ? entry() : nullptr;
    if (!api || api->abi_version != kAbiVersion ||
        api->options_size != sizeof(IpoptSolver::Options) ||
        api->summary_size != sizeof(IpoptSolver::Summary) ||
        api->multipliers_size != sizeof(IpoptSolver::Multipliers)) {
      // Left loaded: unloading a library that may have run constructors of
      // Ipopt or the Fortran runtime is not safe.
      loaded.error = fmt::format(
          "the Ipopt module {} does not belong to this build of nmpc-sim (entry point or "
          "interface version differs); reinstall, or set NMPC_SIM_IPOPT_MODULE",
          path);
      return loaded;
    }
    loaded.api = api;
    return loaded;
  }
  loaded.error = fmt::format(
      "Ipopt is not available: its module {} was not found (tried {}); set "
      "NMPC_SIM_IPOPT_MODULE to its path, or use solver: sqp",
      kFileName, tried.empty() ? "nothing" : tried);
  return loaded;
}

}  // namespace

const Api* Load(std::string* error) {
  static const Loaded loaded = LoadOnce();  // thread-safe initialisation
  if (!loaded.api && error) *error = loaded.error;
  return loaded.api;
}

}  // namespace ipopt_module
}  // namespace nmpc
