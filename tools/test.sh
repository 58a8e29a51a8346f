#!/usr/bin/env bash
# Set up .venv (tools/setup_env.sh) and run the whole test suite: flake8 (ament settings) + pytest.
# Extra arguments go to pytest, e.g. `bash tools/test.sh -k ocean`, or `-m "not ros"` for the
# tests that need no ROS 2 (test/conftest.py marks each test by its folder).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/setup_env.sh"
cd "$root"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
exec "$root/.venv/bin/python" -m pytest -q -p no:cacheprovider "$@"
