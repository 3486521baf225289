#!/usr/bin/env bash
# Run every test (each package's test/ and tests/) in an isolated ROS environment, then make sure nothing
# was left behind: no process of this run, no Fast DDS shared-memory file of a dead process.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
# shellcheck disable=SC1091
set +u; source install/setup.bash; set -u
export DEC_CONFIG_DIR="$ROOT/config"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$(( 20 + RANDOM % 60 ))}"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export DEC_TEST_RUN_ID="pepper-tour-test-$$-$RANDOM"
ROS_LOG_DIR="$(mktemp -d -t dec-roslog-XXXXXX)"
export ROS_LOG_DIR ROS_HOME="$ROS_LOG_DIR"
echo "[test] ROS_DOMAIN_ID=$ROS_DOMAIN_ID (per-test domains are derived from it), ROS_LOG_DIR=$ROS_LOG_DIR"

lint_rc=0
if [[ -z "${DEC_SKIP_LINT:-}" ]]; then
  echo "[test] lint: ruff check (ruff.toml)"
  ruff check "$ROOT" || { echo "[test] the lint gate failed: fix what ruff reports (ruff check --fix fixes many)"; lint_rc=1; }
fi

python -m pytest "$@"
rc=$?
[[ $rc -eq 5 ]] && { echo "[test] no tests were collected"; rc=1; }
[[ $rc -eq 0 && $lint_rc -ne 0 ]] && rc=1

if ! python tools/leftovers.py "$DEC_TEST_RUN_ID"; then
  rc=1
fi
fastdds shm clean >/dev/null 2>&1 || true
rm -rf "$ROS_LOG_DIR"
exit $rc
