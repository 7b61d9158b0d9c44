#!/usr/bin/env bash
# Set up if needed, then run the onshore field-trial example (results in out/onshore_field_trial).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-environment.sh
exec .venv/bin/ploughsim run examples/onshore_field_trial.toml --out out/onshore_field_trial "$@"
