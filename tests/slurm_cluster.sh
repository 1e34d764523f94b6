#!/usr/bin/env bash
# The Slurm tests' fixture (ctest FIXTURES_SETUP / FIXTURES_CLEANUP): `start STAMP` brings up
# scripts/slurm-local unless it runs already (then STAMP records that the tests started it);
# `stop STAMP` stops it only if the tests started it. Where it cannot start (not root, no
# packages), it says why and exits 77, which ctest reports as skipped; the Slurm tests skip too.
set -u
here=$(cd "$(dirname "$0")/.." && pwd)
case "${1:-}" in
  start)
    rm -f "$2"
    if "$here/scripts/slurm-local" status >/dev/null 2>&1; then
      echo "slurm_cluster: the local cluster runs already; the tests use it and leave it running"
      exit 0
    fi
    if [ "$(id -u)" -ne 0 ]; then
      echo "SKIPPED: the Slurm tests need a local cluster, and scripts/slurm-local must run as root to start one"
      exit 77
    fi
    if ! command -v slurmctld >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then
      echo "SKIPPED: slurm-wlm and munge are not installed (scripts/bootstrap installs them)"
      exit 77
    fi
    "$here/scripts/slurm-local" start || exit 1
    touch "$2"
    ;;
  stop)
    if [ -e "$2" ]; then
      "$here/scripts/slurm-local" stop
      rm -f "$2"
    fi
    ;;
  *) echo "usage: tests/slurm_cluster.sh start|stop STAMP" >&2; exit 2 ;;
esac
