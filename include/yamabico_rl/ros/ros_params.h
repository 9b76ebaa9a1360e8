#pragma once
/**
 * @file ros_params.h
 * @brief Reads a configuration struct (the visit() pattern of common/params.h) from a node's private
 * parameters, checks it, logs each effective value once, and refuses unknown private parameters, so
 * that a misspelt key in a YAML file or launch file stops the node instead of being ignored.
 */
#include <ros/ros.h>

#include <cstdint>
#include <set>
#include <sstream>
#include <string>

#include "yamabico_rl/common/params.h"

namespace yamabico_rl {
namespace ros_params {

/** @brief Visitor: assigns each field from `~name` when it is set, remembering the names it knows. */
class Reader {
 public:
  explicit Reader(const ros::NodeHandle& nh) : nh_(nh) {}

  void operator()(const std::string& name, double& v, double, double, const char*) { get(name, v); }
  void operator()(const std::string& name, int& v, double, double, const char*) { get(name, v); }
  void operator()(const std::string& name, bool& v, double, double, const char*) { get(name, v); }
  void operator()(const std::string& name, std::string& v, double, double, const char*) { get(name, v); }
  void operator()(const std::string& name, int64_t& v, double, double, const char*) { getInteger(name, v); }
  void operator()(const std::string& name, long long& v, double, double, const char*) { getInteger(name, v); }
  const std::set<std::string>& known() const { return known_; }

 private:
  template <class T>
  void get(const std::string& name, T& v) {
    known_.insert(name);
    if (!nh_.hasParam(name)) return;
    if (!nh_.getParam(name, v)) {
      throw ParamError("parameter '" + nh_.resolveName(name) + "' has the wrong type");
    }
  }
  /** XmlRpc integers are 32-bit: read as int, widened. */
  template <class T>
  void getInteger(const std::string& name, T& v) {
    int i = static_cast<int>(v);
    get(name, i);
    v = i;
  }
  ros::NodeHandle nh_;
  std::set<std::string> known_;
};

/** @brief Visitor: logs "name = value" once per field. */
class Logger {
 public:
  explicit Logger(std::string node) : node_(std::move(node)) {}
  template <class T>
  void operator()(const std::string& name, const T& v, double, double, const char* doc) {
    std::ostringstream os;
    os << v;
    ROS_INFO("%s: %s = %s  (%s)", node_.c_str(), name.c_str(), os.str().c_str(), doc);
  }

 private:
  std::string node_;
};

/**
 * @brief diagnostic_updater's own private parameter ([s] between /diagnostics messages, default 1):
 * every node with an Updater accepts it.
 */
constexpr const char* kDiagnosticPeriod = "diagnostic_period";

/**
 * @brief Reads, checks and logs `config` from the private handle. `extra_known` lists private
 * parameters read elsewhere (not part of the struct); kDiagnosticPeriod is always known. Throws
 * ParamError naming the parameter.
 */
template <class Config>
void load(const ros::NodeHandle& nh_priv, Config& config, const std::set<std::string>& extra_known = {}) {
  Reader reader(nh_priv);
  config.visit(reader);
  std::vector<std::string> all;
  ros::param::getParamNames(all);
  const std::string ns = nh_priv.getNamespace() + "/";
  for (const std::string& full : all) {
    if (full.compare(0, ns.size(), ns) != 0) continue;
    const std::string rel = full.substr(ns.size());
    if (!reader.known().count(rel) && !extra_known.count(rel) && rel != kDiagnosticPeriod) {
      throw ParamError("unknown parameter '" + full + "' (misspelt? see the node's documented parameters)");
    }
  }
  checkParams(config, ns);
  Logger logger(nh_priv.getNamespace());
  config.visit(logger);
}

}  // namespace ros_params
}  // namespace yamabico_rl
