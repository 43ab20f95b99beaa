// What the trial parse in a child process costs each reader of an OpenCV file: opening the
// da Vinci recording's calibration (2.9 kB) and one arm's kinematics (490 kB) with
// openFileStorageForReading (rules, a forked trial parse, the parse) against OpenCV's open alone,
// with the calling process holding 0 or 1024 MB (fork copies its page tables).
//   build/release/sarpd-bench-file-storage --benchmark_repetitions=3
//   --benchmark_report_aggregates_only=true
// Reported in docs/hardening.md.

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/file_storage.hpp>

namespace {

std::filesystem::path fileOf(const benchmark::State& state) {
  const std::filesystem::path dir = sarpd::shippedDataDir() / "davinci-tooltrack";
  return state.range(0) == 0 ? dir / "out_camera_data.xml" : dir / "sim-PSM1-2016Feb05T175836.xml";
}

// Memory the process holds while it opens the file, touched so that every page is mapped.
std::vector<char> residentMemory(const benchmark::State& state) {
  std::vector<char> memory(static_cast<std::size_t>(state.range(1)) << 20U);
  std::memset(memory.data(), 1, memory.size());
  return memory;
}

void BM_OpenFileStorageForReading(benchmark::State& state) {
  const std::filesystem::path file = fileOf(state);
  const std::vector<char> resident = residentMemory(state);
  for (auto _ : state) {
    cv::FileStorage fs = sarpd::openFileStorageForReading(file);
    benchmark::DoNotOptimize(fs);
  }
}

void BM_OpenCvOpenAlone(benchmark::State& state) {
  const std::string file = fileOf(state).string();
  const std::vector<char> resident = residentMemory(state);
  for (auto _ : state) {
    cv::FileStorage fs(file, cv::FileStorage::READ);
    benchmark::DoNotOptimize(fs);
  }
}

// Arguments: {file (0: calibration, 1: kinematics), resident MB}.
void fileAndMemory(benchmark::internal::Benchmark* b) {
  b->ArgNames({"kinematics", "resident_mb"});
  for (const int64_t file : {0, 1})
    for (const int64_t mb : {0, 1024})
      b->Args({file, mb});
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_OpenFileStorageForReading)->Apply(fileAndMemory);
BENCHMARK(BM_OpenCvOpenAlone)->Apply(fileAndMemory);

}  // namespace
