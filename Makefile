# The two entry points of the README. Each does all set-up on a fresh Debian 12 machine.
#   make demo   install dependencies, build the `sarpd` program (release) and nothing else, run
#               `sarpd demo` on the simulator
#   make test   install dependencies, one build (clang, ASan + UBSan, warnings are errors,
#               docs/hardening.md) and every unit, integration, CLI, ROS and lint test in it
# And what CI runs (.ci/run):
#   make ci     make test, then the ThreadSanitizer build with the threaded tests, then each fuzz
#               target over its corpus plus 20 s of new inputs
#   make test-tsan, make test-fuzz: one of them
# And: make package, a Debian package of the release build (build/release/sarpd_*.deb).
.PHONY: deps test ci test-tsan test-fuzz demo build build-sarpd package bench format clean

deps:
	@echo "== installing the Debian packages sarpd needs (scripts/install-deps.sh) =="
	./scripts/install-deps.sh

test: deps
	@echo "== make test: configuring the asan build (build/asan) =="
	cmake --preset asan
	@echo "== make test: building every target under ASan + UBSan =="
	cmake --build --preset asan
	@echo "== make test: running every test =="
	ctest --preset asan

ci: test
	$(MAKE) test-tsan
	$(MAKE) test-fuzz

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

# Only the program the demo runs: no tests, fuzzers or benchmarks.
build-sarpd: deps
	@echo "== make demo: configuring the release build (build/release) =="
	cmake --preset release
	@echo "== make demo: building the sarpd program =="
	cmake --build --preset release --target sarpd
	@echo "== make demo: built build/release/sarpd =="

demo: build-sarpd
	@echo "== make demo: running sarpd demo (30 s simulated, about 2 min), writing out/demo =="
	./build/release/sarpd demo --out out/demo
	@echo "== make demo: done; see out/demo/demo.mp4 and out/demo/report.md =="

# A Debian package of the release build (CPack, cmake/Install.cmake): build/release/sarpd_*.deb.
package: build
	cd build/release && cpack -G DEB

bench: build
	./build/release/sarpd-bench-kinematics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	./build/release/sarpd-bench-teleop --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	./build/release/sarpd-bench-camera --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
	./build/release/sarpd-bench-window --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
	./build/release/sarpd-bench-acquisition --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
	./build/release/sarpd-bench-file-storage --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

format:
	git ls-files '*.hpp' '*.cpp' | xargs clang-format -i

clean:
	rm -rf build
