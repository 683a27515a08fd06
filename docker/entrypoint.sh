#!/bin/sh
# Entrypoint of the hexapod-dds image: the first argument picks the service, the environment
# gives the options every service shares, and arguments given after the service win over it.
#   gateway|control|monitor|cmd|state_publisher [OPTIONS...]   runs hexapod_<service>
#   anything else                               runs as given (sh, hexapod_monitor --help, ...)
# Environment: ROS_DOMAIN_ID (read by the services themselves), HEXAPOD_NAMESPACE, HEXAPOD_QOS_FILE,
# HEXAPOD_PROFILE, HEXAPOD_ROBOT_FILE, HEXAPOD_FUZZY_FILE (control), HEXAPOD_LOG_LEVEL; unset or
# empty: the service's own default.
set -eu

case "${1:-}" in
  gateway | control | monitor | cmd | state_publisher) exe="hexapod_$1"; service="$1"; shift ;;
  "" | help | -h | --help)
    sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'
    exit 0 ;;
  *) exec "$@" ;;
esac

# args_have OPTION ARGS...: true when ARGS already give OPTION (as OPTION VALUE or OPTION=VALUE).
args_have() {
  opt="$1"; shift
  for a in "$@"; do
    case "$a" in "$opt" | "$opt"=*) return 0 ;; esac
  done
  return 1
}

# Options from the environment go first, each only when the command line does not give it.
from_env() {
  opt="$1"; value="$2"; shift 2
  [ -n "$value" ] || return 0
  args_have "$opt" "$@" && return 0
  env_args="$env_args $opt $(printf '%s' "$value" | sed "s/'/'\\\\''/g; s/^/'/; s/\$/'/")"
}
env_args=""
from_env --namespace "${HEXAPOD_NAMESPACE:-}" "$@"
from_env --qos "${HEXAPOD_QOS_FILE:-}" "$@"
from_env --profile "${HEXAPOD_PROFILE:-}" "$@"
from_env --robot "${HEXAPOD_ROBOT_FILE:-}" "$@"
from_env --log-level "${HEXAPOD_LOG_LEVEL:-}" "$@"
[ "$service" = control ] && from_env --fuzzy "${HEXAPOD_FUZZY_FILE:-}" "$@"
eval "set -- $env_args \"\$@\""
exec "$exe" "$@"
