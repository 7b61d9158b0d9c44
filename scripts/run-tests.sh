#!/usr/bin/env bash
# Set up if needed, then run the test suite (slow tests excluded; add `-m slow` for them).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-environment.sh
exec .venv/bin/python -m pytest -q "$@"
