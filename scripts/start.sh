#!/usr/bin/env bash
# Installs what is missing, builds, and serves the app on the built-in pair.
#   PORT=5173 HOST=localhost scripts/start.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
port="${PORT:-5173}"
host="${HOST:-localhost}"
echo
echo "SphereMorph is at http://${host}:${port}/  (Ctrl-C stops it)"
echo
exec node node_modules/.bin/vite --config web/vite.config.js --host "$host" --port "$port" --strictPort
