#pragma once
// A name stored inline (no heap), so a Model is one fixed-size block.
#include <cstring>
#include <string_view>

#include "hrik/model/capacity.h"

namespace hrik {

class FixedName {
 public:
  FixedName() { data_[0] = '\0'; }
  // Returns false (and stores nothing) if the name does not fit.
  bool assign(std::string_view s) {
    if (s.size() > static_cast<size_t>(kMaxNameLength)) return false;
    std::memcpy(data_, s.data(), s.size());
    data_[s.size()] = '\0';
    return true;
  }
  const char* c_str() const { return data_; }
  std::string_view view() const { return std::string_view(data_); }
  bool operator==(std::string_view s) const { return view() == s; }

 private:
  char data_[kMaxNameLength + 1];
};

}  // namespace hrik
