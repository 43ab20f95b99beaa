#!/usr/bin/env bash
# The dependency rule of docs/architecture.md, for the boundary that matters most: the console
# (include/sarpd/console, src/console) includes nothing of the simulator, the viewer, ROS or the
# command line, so a console that read the simulator's truth does not build; and sarpd_console's
# CMake target links none of them. Prints each breach; fails if there is one.
set -euo pipefail
cd "$1"
status=0
while IFS= read -r line; do
  echo "console includes what it may not: $line" >&2
  status=1
done < <(grep -rnE '#include <sarpd/(sim|viewer|ros|apps|study)/' include/sarpd/console src/console || true)
if grep -nE 'sarpd::(sim|sim_pipeline|sim_report|viewer|viewer_app|ros)\b' src/console/CMakeLists.txt; then
  echo "src/console/CMakeLists.txt links a module above the console" >&2
  status=1
fi
[ "$status" -eq 0 ] && echo "module rule: the console includes and links nothing above it"
exit "$status"
