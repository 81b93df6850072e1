#!/usr/bin/env bash
# Quick start 1: install, build the soma binary (Release) and nothing else, run the default job on
# the built-in subject. scripts/run-tests.sh builds the rest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --target soma
build/release/soma run pipelines/anthropometry.yaml "$@"
