#include "yamabico_rl/common/config_profile.h"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace yamabico_rl {
namespace {

bool isFile(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool isDirectory(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace

ConfigSet::ConfigSet(std::string dir, const std::string& profiles) : dir_(std::move(dir)), profiles_(profiles) {
  std::vector<std::string> names;
  if (!profiles.empty()) {
    std::string::size_type start = 0;
    while (true) {
      const auto comma = profiles.find(',', start);
      names.push_back(profiles.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  for (const std::string& name : names) {
    if (name.empty()) throw ParamError("profile list '" + profiles + "' has an empty name");
    const std::string pdir = name.find('/') != std::string::npos ? name : dir_ + "/profiles/" + name;
    if (!isDirectory(pdir)) {
      throw ParamError("profile '" + name + "': no directory '" + pdir + "' (the profiles are the directories of " +
                       dir_ + "/profiles/)");
    }
    std::error_code ec;
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(pdir, ec)) files.push_back(entry.path().filename().string());
    if (ec) throw ParamError("profile '" + name + "': cannot list '" + pdir + "': " + ec.message());
    std::sort(files.begin(), files.end());
    for (const std::string& f : files) {
      const bool yaml = f.size() > 5 && f.compare(f.size() - 5, 5, ".yaml") == 0;
      if (!yaml || !isFile(pdir + "/" + f) || !isFile(path(f))) {
        throw ParamError("profile '" + name + "': '" + pdir + "/" + f + "' overlays no config file of " + dir_ +
                         " (a profile holds X.yaml files, each with the keys of " + dir_ + "/X.yaml it changes)");
      }
    }
    profile_dirs_.push_back(pdir);
  }
}

std::vector<std::string> ConfigSet::overlays(const std::string& file) const {
  std::vector<std::string> out;
  for (const std::string& p : profile_dirs_) {
    if (isFile(p + "/" + file)) out.push_back(p + "/" + file);
  }
  return out;
}

}  // namespace yamabico_rl
