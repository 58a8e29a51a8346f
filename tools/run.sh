#!/usr/bin/env bash
# Set up .venv (tools/setup_env.sh) and start the ship_sim node on its built-in default
# (the thesis torus on the mild Ochi sea). Extra arguments go to the node, e.g.
# `bash tools/run.sh --ros-args --params-file config/cargo.yaml`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/setup_env.sh"
cd "$root"
exec "$root/.venv/bin/ship_sim_node" "$@"
