# Sourced: lease_domain [FIRST LAST] exports ROS_DOMAIN_ID as a DDS domain no other leasing process
# (a test, hexapod_experiment, another script) uses, 1-100 by default: below Linux's ephemeral
# ports (docs/interop.md), with the lock files of include/hexapod/proc/domain_lease.hpp. The lease
# lasts as long as the shell that sourced this. A ROS_DOMAIN_ID already set is kept.
lease_domain() {
  [ -n "${ROS_DOMAIN_ID:-}" ] && return 0
  local first=${1:-1} last=${2:-100} n id k
  n=$((last - first + 1))
  for k in $(seq 0 $((n - 1))); do
    id=$((first + (RANDOM + k) % n))
    exec {hexapod_domain_lock}> "/tmp/hexapod-dds-domain-$id.lock"
    if flock -n "$hexapod_domain_lock"; then
      export ROS_DOMAIN_ID=$id
      return 0
    fi
    exec {hexapod_domain_lock}>&-
  done
  echo "lease_domain: no free DDS domain in $first..$last" >&2
  return 1
}
