// Regression test for LeakSanitizer's crash at exit in GCC 12's runtime, which failed CI's
// viewer_session_test twice in a row ("Tracer caught signal 11: addr=0x2e40 ... LeakSanitizer has
// encountered a fatal error", after all its tests had passed).
//
// The cause (google/sanitizers#1322): the runtime intercepts __tls_get_addr to learn where each
// thread's dynamic TLS blocks lie. A block that starts 16 bytes into a page, it takes for
// glibc 2.19's layout and reads the block's start and size from a "header" in the 16 bytes before
// it. Under ASan those bytes are the allocator's chunk header, so LeakSanitizer's tracer scans a
// range that starts near address 0 and dies. A 32-byte block sits 16 bytes into its chunk and one
// chunk of that size in 256 starts a page, so which process crashes depends only on the order of
// its allocations: a suite of GL tests in one process (Mesa's driver has 32 bytes of TLS) met it on
// CI's machine every time and never here.
//
// The fix is the runtime option intercept_tls_get_addr=0, in the asan test preset's ASAN_OPTIONS
// (docs/hardening.md says why nothing is lost). This program builds the crash on purpose: it makes
// the next 32-byte allocation start 16 bytes into a page, then lets glibc allocate its dynamic TLS
// block there, keeps the only pointer to a heap block in it, and returns. With the option the leak
// check at exit runs and passes, which also shows that the heap block is still found through the
// dynamic TLS (no false leak); without the option the tracer crashes and the process exits
// non-zero.
//
// Usage: sarpd_lsan_dynamic_tls <path of the dynamic_tls_block module>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <dlfcn.h>
#include <vector>

namespace {

constexpr std::uintptr_t kPageBytes = 4096;
constexpr std::uintptr_t kGlibc219HeaderBytes = 16;  // where the runtime's guess looks
constexpr std::size_t kBlockBytes = 32;              // the module's TLS, as glibc mallocs it
constexpr std::size_t kMaxFillers = 200000;

std::uintptr_t pageOffset(const void* p) {
  return reinterpret_cast<std::uintptr_t>(p) % kPageBytes;
}

// Out of line, so that the pointer is left nowhere but in the TLS block (not in main's frame).
[[gnu::noinline]] void keepOnlyInTls(void** tls_block) {
  tls_block[0] = std::malloc(1000);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <dynamic_tls_block module>\n", argv[0]);
    return 2;
  }
  void* module = dlopen(argv[1], RTLD_NOW);
  if (module == nullptr) {
    std::fprintf(stderr, "cannot load %s: %s\n", argv[1], dlerror());
    return 2;
  }
  using BlockAddress = void** (*)();
  auto* const block_address =
      reinterpret_cast<BlockAddress>(dlsym(module, "sarpd_test_tls_block_address"));
  if (block_address == nullptr) {
    std::fprintf(stderr, "%s has no sarpd_test_tls_block_address\n", argv[1]);
    return 2;
  }

  // ASan hands out the chunks of one size class one after another: allocate until the last two
  // were consecutive and the next one will start 16 bytes into a page.
  std::vector<void*> fillers;
  fillers.reserve(kMaxFillers);
  bool placed = false;
  while (!placed && fillers.size() < kMaxFillers) {
    fillers.push_back(std::malloc(kBlockBytes));
    if (fillers.size() >= 2) {
      const auto last = reinterpret_cast<std::uintptr_t>(fillers.back());
      const auto stride = last - reinterpret_cast<std::uintptr_t>(fillers[fillers.size() - 2]);
      placed =
          stride > 0 && stride < kPageBytes && (last + stride) % kPageBytes == kGlibc219HeaderBytes;
    }
  }
  void** const block = block_address();  // glibc allocates the block here
  const std::uintptr_t offset = pageOffset(block);
  for (void* filler : fillers) {
    std::free(filler);
  }
  if (offset != kGlibc219HeaderBytes) {
    // The case was not built, so a pass would prove nothing: fail, and say why.
    std::fprintf(stderr,
                 "the dynamic TLS block landed %zu bytes into its page, not %zu; is this an "
                 "ASan build?\n",
                 static_cast<std::size_t>(offset), static_cast<std::size_t>(kGlibc219HeaderBytes));
    return 3;
  }
  keepOnlyInTls(block);
  std::printf("dynamic TLS block at %p, %zu bytes into its page; LeakSanitizer checks at exit\n",
              static_cast<const void*>(block), static_cast<std::size_t>(offset));
  return 0;
}
