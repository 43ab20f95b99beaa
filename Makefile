# The two entry points of the README. Each does all set-up on a fresh Debian 12 machine.
#   make test   install dependencies, configure (CI preset: warnings are errors), build, run every test
#   make demo   install dependencies, build a release binary, run `sarpd demo` on the simulator
.PHONY: deps test demo build bench format clean

deps:
	./scripts/install-deps.sh

test: deps
	cmake --preset ci
	cmake --build --preset ci
	ctest --preset ci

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
