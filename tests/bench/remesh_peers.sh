#!/bin/sh
# Peer comparison (manual, not in ctest): MeshLab's screened Poisson (meshlabserver),
# Open3D's Poisson and ours on the same cleaned MakeHuman scan, each timed with /usr/bin/time -v
# (wall time, peak RSS) and scored by remesh_tool against the truth. Prints a Markdown table.
# meshlabserver 2020.09 needs an OpenGL context even for filters: it runs under xvfb-run (xvfb).
#   tests/bench/remesh_peers.sh [BUILD_DIR]     (default build/release; needs meshlab, python3-open3d)
set -eu
BUILD=${1:-build/release}
HERE=$(dirname "$0")
WORK=${TMPDIR:-/tmp}/soma-remesh-peers
mkdir -p "$WORK"
"$BUILD/tests/bench/remesh_tool" make-scan "$WORK"
exec /usr/bin/python3 "$HERE/remesh_peers.py" "$BUILD/tests/bench/remesh_tool" "$WORK"
