#!/usr/bin/env bash
# Mutation check: see scripts/mutants.py (make mutants; docs/TESTING.md has the current result).
set -euo pipefail
exec /usr/bin/python3 "$(dirname "$0")/mutants.py" "$@"
