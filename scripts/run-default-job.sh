#!/usr/bin/env bash
# Quick start 1: install, build (Release), run the default job on the built-in subject.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/release/soma run pipelines/anthropometry.yaml "$@"
