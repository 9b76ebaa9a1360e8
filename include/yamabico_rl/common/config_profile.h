#pragma once
/**
 * @file config_profile.h
 * @brief The package's configuration as every tool and launch file reads it: a config directory
 * (config/: sim.yaml, tracker.yaml, quantizer.yaml, som.yaml, train.yaml, ...) and, on top of it, profiles.
 *
 * A profile is a directory (config/profiles/<name>/) of overlay files: each holds only the keys in which the
 * profile differs from the file of the same name in the config directory. The one rule: a config file X.yaml
 * is read whole, then X.yaml of each profile that has one, in the order the profiles are given; every file is
 * checked as the config file itself is (an unknown key or an out-of-range value is refused, naming the file).
 * A profile file that overlays no config file of the directory (a misspelt name) is refused too.
 *
 * The launch files follow the same rule with `profile:=NAME`: they load the profile's sim.yaml after the
 * simulator's file and its train.yaml after train.yaml, so every profile holds both (an empty map where it
 * changes nothing).
 */
#include <string>
#include <vector>

#include "yamabico_rl/common/yaml_params.h"

namespace yamabico_rl {

/** @brief A config directory and the profiles laid over it (see the file comment). */
class ConfigSet {
 public:
  /**
   * @param dir the config directory
   * @param profiles "" (none), a profile name ("paper": dir/profiles/paper), a path to a profile directory
   *        (anything with a '/'), or several of these separated by commas, applied in that order
   * @throws ParamError when a profile is not a directory, or holds a file that is not X.yaml for a config
   *         file X.yaml of @p dir
   */
  explicit ConfigSet(std::string dir, const std::string& profiles = "");

  /** @brief The config directory. */
  const std::string& dir() const { return dir_; }
  /** @brief The profiles as given ("paper", "paper,onestep"); "" for none. */
  const std::string& profiles() const { return profiles_; }
  /** @brief The profile directories, in the order they apply. */
  const std::vector<std::string>& profileDirs() const { return profile_dirs_; }
  /** @brief dir/file. */
  std::string path(const std::string& file) const { return dir_ + "/" + file; }
  /** @brief The overlays that apply to config file @p file (PROFILE_DIR/file for each profile that has one). */
  std::vector<std::string> overlays(const std::string& file) const;

  /**
   * @brief Reads config file @p file of the directory (or @p base, another copy of it, when not empty), then
   * its overlays, into @p config; each checked (readYamlParams). Fields no file names keep their values.
   */
  template <class Config>
  void load(const std::string& file, Config& config, bool allow_unknown = false, const std::string& base = "") const {
    loadYamlParams(base.empty() ? path(file) : base, config, allow_unknown);
    for (const std::string& o : overlays(file)) loadYamlParams(o, config, allow_unknown);
  }

 private:
  std::string dir_;
  std::string profiles_;
  std::vector<std::string> profile_dirs_;
};

}  // namespace yamabico_rl
