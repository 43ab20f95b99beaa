#pragma once
// LeakSanitizer and Mesa's driver (docs/hardening.md, "Suppressions"). Mesa's DRI driver
// (llvmpipe here) allocates one-time globals that it never frees, and eglTerminate unloads it
// (dlclose) before LeakSanitizer looks at exit: its frames then have no module name, and a
// suppression file cannot tell them from sarpd's. In ASan builds pinDriversForLeakReports()
// marks the loaded DRI drivers RTLD_NODELETE, so that they stay mapped to the end and
// tests/sanitizers/lsan.supp names them; sarpd's own leaks are still reported. In other builds
// it does nothing.
#if defined(__SANITIZE_ADDRESS__)
#define SARPD_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SARPD_LSAN 1
#endif
#endif

#if defined(SARPD_LSAN)
#include <dlfcn.h>
#include <link.h>
#include <string_view>
#endif

namespace sarpd::render::detail {

inline void pinDriversForLeakReports() {
#if defined(SARPD_LSAN)
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void*) -> int {
        const std::string_view name = info->dlpi_name != nullptr ? info->dlpi_name : "";
        // The handle is kept on purpose: the driver must never be unloaded.
        if (name.ends_with("_dri.so"))
          (void)dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
        return 0;
      },
      nullptr);
#endif
}

}  // namespace sarpd::render::detail
