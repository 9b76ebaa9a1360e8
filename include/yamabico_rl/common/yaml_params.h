#pragma once
/**
 * @file yaml_params.h
 * @brief Reads a configuration struct from a YAML file through its visit() description.
 */
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "yamabico_rl/common/params.h"

namespace yamabico_rl {

/** @brief The parts of a nested parameter name: "camera/width" -> {"camera", "width"}. */
inline std::vector<std::string> splitParamName(const std::string& name) {
  std::vector<std::string> parts;
  std::string::size_type start = 0;
  while (true) {
    const auto slash = name.find('/', start);
    parts.push_back(name.substr(start, slash == std::string::npos ? std::string::npos : slash - start));
    if (slash == std::string::npos) return parts;
    start = slash + 1;
  }
}

/** @brief Visitor that assigns fields from a YAML map; keys absent from the file keep their defaults. */
class YamlParamReader {
 public:
  YamlParamReader(const YAML::Node& root, std::string source) : root_(root), source_(std::move(source)) {}

  template <class T>
  void operator()(const std::string& name, T& value, double, double, const char*) {
    const YAML::Node node = lookup(name);
    if (!node.IsDefined()) return;
    try {
      value = node.as<T>();
    } catch (const YAML::Exception&) {
      throw ParamError(source_ + ": key '" + name + "' has a value of the wrong type");
    }
  }
  /** @brief Names of the keys that were found (to report unknown keys). */
  const std::set<std::string>& used() const { return used_; }

 private:
  YAML::Node lookup(const std::string& name) {
    // yaml-cpp's Node::operator= assigns content, not the handle: walk with reset() on const nodes.
    YAML::Node node;
    node.reset(root_);
    for (const std::string& part : splitParamName(name)) {
      const YAML::Node& cur = node;
      if (!cur.IsMap() || !cur[part]) return YAML::Node(YAML::NodeType::Undefined);
      node.reset(cur[part]);
    }
    used_.insert(name);
    return node;
  }

  YAML::Node root_;
  std::string source_;
  std::set<std::string> used_;
};

/** @brief Visitor that writes each field into a YAML map, nesting "a/b" names (the inverse of the reader). */
class YamlParamWriter {
 public:
  explicit YamlParamWriter(YAML::Node root) : root_(root) {}
  template <class T>
  void operator()(const std::string& name, const T& value, double, double, const char*) {
    const std::vector<std::string> parts = splitParamName(name);
    YAML::Node node;
    node.reset(root_);
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      if (!node[parts[i]]) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      YAML::Node child = node[parts[i]];
      node.reset(child);
    }
    node[parts.back()] = value;
  }

 private:
  YAML::Node root_;
};

/** @brief The YAML map of a config (every field, nested by '/'). */
template <class Config>
YAML::Node configToYaml(Config& config) {
  YAML::Node root(YAML::NodeType::Map);
  YamlParamWriter writer(root);
  config.visit(writer);
  return root;
}

/** @brief Collects every leaf key path of a YAML map ("camera/width"). */
inline void yamlLeafKeys(const YAML::Node& node, const std::string& prefix, std::set<std::string>& out) {
  if (!node.IsMap()) {
    out.insert(prefix);
    return;
  }
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    yamlLeafKeys(kv.second, prefix.empty() ? key : prefix + "/" + key, out);
  }
}

/**
 * @brief Loads and checks a config from a YAML map. Unknown keys are an error (a misspelt key must
 * never be silently ignored), as are wrong types and out-of-range values. `allow_unknown` is for a
 * file that also holds keys of another reader (a node's file read by a tool for the core's part).
 */
template <class Config>
void readYamlParams(const YAML::Node& root, Config& config, const std::string& source, bool allow_unknown = false) {
  if (root && !root.IsNull() && !root.IsMap()) throw ParamError(source + ": expected a map of parameters");
  YamlParamReader reader(root, source);
  config.visit(reader);
  std::set<std::string> keys;
  if (root && root.IsMap()) yamlLeafKeys(root, "", keys);
  for (const auto& k : keys) {
    if (!allow_unknown && !reader.used().count(k)) throw ParamError(source + ": unknown parameter '" + k + "'");
  }
  checkParams(config);
}

/** @brief Loads a config from a YAML file (see readYamlParams). */
template <class Config>
void loadYamlParams(const std::string& path, Config& config, bool allow_unknown = false) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ParamError("cannot read config '" + path + "': " + e.what());
  }
  readYamlParams(root, config, path, allow_unknown);
}

}  // namespace yamabico_rl
