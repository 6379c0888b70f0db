#!/usr/bin/env bash
# Installs Debian's slurm-wlm and munge (a real single-node Slurm for crates/helinav/tests/slurm.rs,
# docs/cluster.md). Idempotent and quiet: does nothing when sbatch, slurmctld, slurmd and munged are
# already there. Needs root and apt-get; exits 0 without installing where they are missing (the
# test then skips, or fails under CI=true).
set -euo pipefail
have() { command -v "$1" >/dev/null 2>&1; }
if have sbatch && have slurmctld && have slurmd && have munged; then
  exit 0
fi
if [ "$(id -u)" != 0 ] || ! have apt-get; then
  echo "setup-slurm: not root or no apt-get: slurm-wlm and munge not installed" >&2
  exit 0
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >/dev/null
apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
