#!/usr/bin/env bash
# Regenerates docs/scenarios.md: the hand-written header, then the key tables
# printed by the parser itself (tests/unit/test_docs.cc checks they agree).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${NMPC_SIM:-build/apps/nmpc-sim/nmpc-sim}
{ cat docs/scenarios.header.md; echo "<!-- keys:begin -->"; "$bin" keys; echo "<!-- keys:end -->"; } > docs/scenarios.md.tmp
mv docs/scenarios.md.tmp docs/scenarios.md
