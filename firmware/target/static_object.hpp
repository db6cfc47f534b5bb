#pragma once
// Storage for an object that lives for the rest of the program but needs run-time constructor arguments
// (ports over files named on the command line, the ECU over those ports). The storage is static, so the
// object is in .bss and counted by the linker map, not hidden on the stack; it is never destroyed, so no
// exit-time destructor registration (atexit) is linked in.

#include <new>
#include <utility>

namespace mu::target {

template <typename T>
class StaticObject {
 public:
  template <typename... Arguments>
  T& construct(Arguments&&... arguments) {
    return *::new (static_cast<void*>(storage_)) T(std::forward<Arguments>(arguments)...);
  }

 private:
  alignas(T) unsigned char storage_[sizeof(T)];
};

}  // namespace mu::target
