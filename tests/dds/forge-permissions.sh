#!/bin/sh
# forge-permissions.sh PKI_DIR OUT_DIR: the attack of CVE-2023-24010 on a PKI of scripts/make-certs.sh.
# The holder of the monitor identity (PKI_DIR/monitor/, its key included) signs, with its own key, a
# permissions document that grants it the control service's topics (joint_commands among them),
# and makes OUT_DIR/monitor/ a --secure directory for it:
#   monitor.pem, monitor.key, identity_ca.pem, governance.p7s   copied from PKI_DIR/monitor/
#   permissions.p7s        the forged grant, S/MIME signed by monitor.pem
#   permissions_ca.pem     permissions CA, then identity CA: the forger's own participant accepts its
#                          forgery and the robot's real documents, and names the robot's permissions
#                          CA in its handshake (Fast DDS compares the first one's subject), so what
#                          can refuse it is only the robot's signature check
# Fast DDS 2.9.1+deb12u2 verifies a permissions document by chain only: a robot whose permissions
# CA is its identity CA (one CA for both) accepts the forgery; with the two CAs of make-certs.sh it
# does not (tests/dds/test_security_forgery.cpp, scripts/measure-security.sh --forgery).
set -eu
PKI="${1:?usage: forge-permissions.sh PKI_DIR OUT_DIR}"
OUT="${2:?usage: forge-permissions.sh PKI_DIR OUT_DIR}"
SRC="$PKI/monitor"
[ -r "$SRC/monitor.key" ] || { echo "forge-permissions.sh: no $SRC/monitor.key" >&2; exit 2; }
umask 077
mkdir -p "$OUT/monitor"
cp "$SRC/monitor.pem" "$SRC/monitor.key" "$SRC/identity_ca.pem" "$SRC/governance.p7s" "$OUT/monitor/"
cat "$SRC/permissions_ca.pem" "$SRC/identity_ca.pem" > "$OUT/monitor/permissions_ca.pem"
subject="$(openssl x509 -in "$SRC/monitor.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
from="$(date -u -d 'yesterday' +%Y-%m-%dT00:00:00)"
until="$(date -u -d 'next year' +%Y-%m-%dT00:00:00)"
topics() { for t in "$@"; do case "$t" in diagnostics) echo "<topic>rt/diagnostics</topic>" ;; *) echo "<topic>rt/*/$t</topic>" ;; esac; done; }
cat > "$OUT/monitor/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds>
  <permissions>
    <grant name="forged">
      <subject_name>$subject</subject_name>
      <validity><not_before>$from</not_before><not_after>$until</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish><topics>$(topics joint_commands stability gait_state diagnostics)</topics></publish>
        <subscribe><topics>$(topics joint_states imu gateway_status gait_command cmd_vel)</topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
openssl smime -sign -text -in "$OUT/monitor/permissions.xml" -out "$OUT/monitor/permissions.p7s" \
  -signer "$SRC/monitor.pem" -inkey "$SRC/monitor.key"
