#!/usr/bin/env bash
# `make test-cluster`: bring up the local one-node SLURM cluster (tools/slurm/start.sh), run
# tests/test_cluster.py against it (config/test.yaml locally and through profiles/slurm,
# compared), and stop the cluster whatever happened. Needs root on Debian (start.sh installs
# slurm-wlm and munge with apt-get when they are missing).
set -euo pipefail
cd "$(dirname "$0")/../.."
PYTHON=${PYTHON:-.venv/bin/python}

trap 'tools/slurm/stop.sh' EXIT
tools/slurm/start.sh
start=$SECONDS
DRONEGO_TEST_CLUSTER=1 "$PYTHON" -m pytest tests/test_cluster.py -v -s -p no:cacheprovider "$@"
echo "test-cluster: the cluster test took $((SECONDS - start)) s"
