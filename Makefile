# The two entry points of the README. Each does all set-up on a fresh Debian 12 machine.
#   make test   install dependencies; then the three sanitizer builds (warnings are errors,
#               docs/hardening.md): every test under AddressSanitizer + UBSan but three ROS launch
#               tests, which run once, under ThreadSanitizer with the other threaded programs;
#               each fuzz target over its corpus plus 20 s of new inputs
#   make test-asan, make test-tsan, make test-fuzz: one of them
#   make demo   install dependencies, build a release binary, run `sarpd demo` on the simulator
.PHONY: deps test test-asan test-tsan test-fuzz demo build bench format clean

deps:
	./scripts/install-deps.sh

test: deps
	$(MAKE) test-asan
	$(MAKE) test-tsan
	$(MAKE) test-fuzz

test-asan:
	cmake --preset asan
	cmake --build --preset asan
	ctest --preset asan

test-tsan:
	cmake --preset tsan
	cmake --build --preset tsan
	ctest --preset tsan

test-fuzz:
	cmake --preset fuzz
	cmake --build --preset fuzz
	./scripts/fuzz.sh --seconds 20 --jobs 2

build: deps
	cmake --preset release
	cmake --build --preset release

demo: build
	./build/release/sarpd demo --out out/demo

bench: build
	./build/release/sarpd-bench-kinematics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	./build/release/sarpd-bench-teleop --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	./build/release/sarpd-bench-camera --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
	./build/release/sarpd-bench-window --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
	./build/release/sarpd-bench-acquisition --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

format:
	git ls-files '*.hpp' '*.cpp' | xargs clang-format -i

clean:
	rm -rf build
