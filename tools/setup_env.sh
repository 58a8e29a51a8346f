#!/usr/bin/env bash
# Create (or update) the project venv in .venv with everything the node, CLI and tests need.
# Idempotent: re-running only installs what changed. Needs Python 3.11 and the package index.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
stamp="$venv/.ship_sim_installed"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
if [ ! -f "$stamp" ] || [ "$root/setup.py" -nt "$stamp" ]; then
    echo "ship_sim: installing into $venv (first run takes about a minute)" >&2
    # The machine's pip config lists local mirrors that may be absent: hide those warnings.
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
        -e "$root[ros,export,test,viewer,seakeeping]" 2>&1 | { grep -v -e '^WARNING: Location' \
        -e 'BuildBackendWarning' -e 'warnings.warn' || true; } >&2
    touch "$stamp"
fi
# tf2_msgs (/tf, /tf_static) has no wheel: generate and compile it once from its .msg with the
# wheels' rosidl generators (tools/build_tf2_msgs.py, a few seconds; docs/ros.md "Frames and
# TF"). Without a C compiler it says why, and the node runs without /tf.
if [ ! -f "$venv/share/tf2_msgs/msg/TFMessage.json" ]; then
    "$venv/bin/python" "$root/tools/build_tf2_msgs.py" || true
fi
