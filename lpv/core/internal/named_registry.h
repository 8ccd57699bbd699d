// A process-wide registry of values by name (not installed): the campaign
// plants (lpv/campaign/campaign_plant.h) and the named time signals
// (lpv/campaign/time_signal.h) are kept in one each. Entries are never
// removed, so a pointer returned by Find stays valid; Put replaces the
// value of a name in place. Thread-safe.
#ifndef LPV_CORE_INTERNAL_NAMED_REGISTRY_H_
#define LPV_CORE_INTERNAL_NAMED_REGISTRY_H_

#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace lpv::internal {

template <typename T>
class NamedRegistry {
 public:
  void Put(const std::string& name, T value) {
    const std::lock_guard<std::mutex> lock(mutex_);
    entries_[name] = std::move(value);
  }
  /// The value registered under `name`, or nullptr.
  const T* Find(const std::string& name) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = entries_.find(name);
    return it == entries_.end() ? nullptr : &it->second;
  }
  /// The registered names, sorted.
  std::vector<std::string> Names() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> names;
    for (const auto& entry : entries_) names.push_back(entry.first);
    return names;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, T> entries_;
};

}  // namespace lpv::internal

#endif  // LPV_CORE_INTERNAL_NAMED_REGISTRY_H_
