#!/usr/bin/env bash
# Sets up and builds isu, then runs the main job on its built-in default: the source's
# Chart 6-10 instrument one-sigmas, all four orientation cases, level and gyrocompass
# alignment at latitude 45 deg. Prints the table and writes the JSON budget to budget.json.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
echo "running: isu budget --out budget.json $*" >&2
./build/cli/isu budget --out budget.json "$@"
