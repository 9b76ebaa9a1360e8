#pragma once
/**
 * @file wrapper_nodelet.h
 * @brief The one nodelet shell around a node wrapper (SimRos, TrackerRos, QuantizerRos, PolicyRos):
 * onInit() builds the wrapper from the nodelet's node handles. A wrapper that cannot start (a bad
 * parameter, a missing policy or map) logs the reason as FATAL and rethrows, so that the nodelet
 * manager reports the load as failed instead of keeping a nodelet that does nothing.
 */
#include <nodelet/nodelet.h>

#include <exception>
#include <memory>

namespace yamabico_rl {

template <class Wrapper>
class WrapperNodelet : public nodelet::Nodelet {
 protected:
  /** @brief The wrapper; null before onInit() or when it failed. */
  Wrapper* wrapper() { return wrapper_.get(); }

 private:
  void onInit() override {
    try {
      wrapper_ = std::make_unique<Wrapper>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL("%s: %s", getName().c_str(), e.what());
      throw;
    }
  }

  std::unique_ptr<Wrapper> wrapper_;
};

}  // namespace yamabico_rl
