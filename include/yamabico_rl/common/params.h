#pragma once
/**
 * @file params.h
 * @brief One description per configuration field, shared by every reader.
 *
 * Each configuration struct has a `template <class V> void visit(V& v)` that calls
 * `v(name, field, min, max, doc)` once per field. The YAML reader (tools, trainer), the ROS
 * parameter reader (nodes) and the range check are all visitors, so a key is spelled in exactly
 * one place and a bad value is refused with one message naming the key and its allowed range.
 * Nested groups use '/' in names ("camera/width"), which maps to nested YAML maps and to ROS
 * private parameter namespaces alike.
 */
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace yamabico_rl {

/** @brief A configuration value that is missing, malformed or outside its allowed range. */
class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/** @brief Visitor that checks each numeric field against its [min, max] range. */
class ParamChecker {
 public:
  explicit ParamChecker(std::string prefix = "") : prefix_(std::move(prefix)) {}

  template <class T>
  void operator()(const std::string& name, const T& value, double min, double max, const char* /*doc*/) {
    const double v = static_cast<double>(value);
    if (!std::isfinite(v) || v < min || v > max) {
      std::ostringstream os;
      os << "parameter '" << prefix_ << name << "' = " << value << " is outside its allowed range [" << min
         << ", " << max << "]";
      throw ParamError(os.str());
    }
  }
  void operator()(const std::string&, const std::string&, double, double, const char*) {}

 private:
  std::string prefix_;
};

/** @brief Checks every field of a config struct; throws ParamError naming the first bad one. */
template <class Config>
void checkParams(Config& config, const std::string& prefix = "") {
  ParamChecker checker(prefix);
  config.visit(checker);
}

/**
 * @brief Adapts a visitor so that every name gets a prefix ("learning/" + name): lets one file hold
 * several configs in sections.
 */
template <class V>
class PrefixedVisitor {
 public:
  PrefixedVisitor(V& inner, std::string prefix) : inner_(inner), prefix_(std::move(prefix)) {}
  template <class T>
  void operator()(const std::string& name, T& value, double min, double max, const char* doc) {
    inner_(prefix_ + name, value, min, max, doc);
  }

 private:
  V& inner_;
  std::string prefix_;
};

}  // namespace yamabico_rl
