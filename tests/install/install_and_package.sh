#!/usr/bin/env bash
# `cmake --install` and `make package` (issue 33): the installed tree has the program, the
# libraries, the headers, the shipped data and the licences; the installed program reads the
# installed data and runs a demo from another folder; the Debian package CPack makes holds the
# same files under /usr and says what it depends on.
#   install_and_package.sh BUILD_DIR
set -euo pipefail
BUILD="$1"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

PREFIX="$WORK/inst"
cmake --install "$BUILD" --prefix "$PREFIX" >"$WORK/install.log" || fail "cmake --install: $(tail -5 "$WORK/install.log")"
for f in bin/sarpd share/sarpd/data/davinci-tooltrack/out_camera_data.xml \
         share/sarpd/data/dvrk/README.md include/sarpd/common/error.hpp \
         include/sarpd/console/console.hpp lib/libsarpd_common.a lib/libsarpd_tracking.a \
         share/doc/sarpd/copyright share/doc/sarpd/THIRD_PARTY.md; do
  [ -e "$PREFIX/$f" ] || fail "cmake --install did not install $f"
done
cmp -s "$PREFIX/share/doc/sarpd/copyright" "$(dirname "$0")/../../LICENSE" ||
  fail "share/doc/sarpd/copyright is not the LICENSE"

# From another folder, the installed program reads the installed data, not the source tree's.
mkdir "$WORK/elsewhere"
cd "$WORK/elsewhere"
"$PREFIX/bin/sarpd" --version >"$WORK/version" || fail "the installed sarpd --version failed"
grep -qxF "data: $PREFIX/share/sarpd/data" "$WORK/version" ||
  fail "the installed program does not read the installed data: $(cat "$WORK/version")"
"$PREFIX/bin/sarpd" demo --duration 1 --world nominal --no-tracking --out demo >"$WORK/demo.log" 2>&1 ||
  fail "the installed sarpd demo failed: $(tail -5 "$WORK/demo.log")"
[ -s demo/demo.mp4 ] && [ -s demo/metrics.json ] || fail "the installed demo wrote no video or metrics"

# The Debian package: the same files under /usr, and its dependencies.
cpack -G DEB --config "$BUILD/CPackConfig.cmake" -B "$WORK/pkg" >"$WORK/cpack.log" 2>&1 ||
  fail "cpack: $(tail -5 "$WORK/cpack.log")"
deb=$(ls "$WORK"/pkg/sarpd_*_amd64.deb 2>/dev/null | head -1)
[ -n "$deb" ] || fail "cpack made no sarpd_*_amd64.deb: $(ls "$WORK/pkg")"
dpkg-deb -c "$deb" | awk '{ print $NF }' >"$WORK/files"
for f in ./usr/bin/sarpd ./usr/share/sarpd/data/davinci-tooltrack/out_camera_data.xml \
         ./usr/include/sarpd/common/error.hpp ./usr/lib/libsarpd_common.a \
         ./usr/share/doc/sarpd/copyright; do
  grep -qxF "$f" "$WORK/files" || fail "the package lacks $f"
done
if [ -x "$BUILD/ros/sarpd/bin/sarpd_console" ]; then
  for f in ./usr/share/sarpd/ros/sarpd/package.xml ./usr/share/sarpd/ros/sarpd/bin/sarpd_console \
           ./usr/share/sarpd/ros/sarpd/launch/sim.launch; do
    grep -qxF "$f" "$WORK/files" || fail "the package lacks the ROS package's $f"
  done
fi
outside=$(grep -v '^\./usr/' "$WORK/files" | grep -vxF './' || true)
[ -z "$outside" ] || fail "the package has files outside /usr: $outside"
depends=$(dpkg-deb -f "$deb" Depends)
for d in libopencv-core406 plplot-driver-cairo libgl1-mesa-dri; do
  grep -qF "$d" <<<"$depends" || fail "the package does not depend on $d: $depends"
done
echo "install and package: $(wc -l <"$WORK/files") entries in $(basename "$deb")"
