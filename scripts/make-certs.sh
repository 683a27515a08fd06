#!/bin/sh
# make-certs.sh OUT_DIR: a DDS-Security setup for the hexapod services (Fast DDS builtin plugins),
# with two CAs: Debian's Fast DDS 2.9.1 has no fix for CVE-2023-24010 and accepts a permissions
# document signed by any certificate that chains to its permissions CA, so with one CA any identity
# could sign its own permissions. Identities chain to the identity CA only, which the permissions
# CA never signs: no service key can sign a permissions document another participant accepts.
#
#   OUT_DIR/ca/                      never deployed: the two CA keys (and certificates, for --ca)
#     identity_ca.key, permissions_ca.key
#   OUT_DIR/<name>/                  what the service <name> is given, and all it is given:
#     identity_ca.pem                the identity CA: signs identity certificates only
#     permissions_ca.pem             the permissions CA: signs governance and permissions only
#     <name>.pem, <name>.key         its identity (CN=<name>,O=Hexapod,C=ES) and private key
#     governance.p7s                 discovery, liveliness and data encrypted, no unauthenticated joins
#     permissions.p7s                its one grant (what it may publish and subscribe)
#   OUT_DIR/public/                  the unsigned documents, for reading
# Names: gateway control monitor operator state_publisher. `--secure OUT_DIR` reads OUT_DIR/<identity>/ only.
#
# Options:
#   --ca DIR              sign with the CAs of an earlier run (DIR/ca/) instead of making new ones
#   --identities "A B"    identities to make (default: gateway control monitor operator state_publisher)
#   --valid-from  T       validity of identities and grants, T as YYYYMMDDHHMMSSZ (UTC);
#   --valid-until T       default: today 00:00:00Z until 2 years later. The CAs are valid 10 years.
#   --domains "LO HI"     DDS domains the governance and grants cover (default: 0 232)
#
# Fast DDS 2.9 pitfalls handled here (docs/security.md): the signature must be ecdsa-with-SHA256;
# <subject_name> must be in RFC 2253 order, so it is read back from each certificate; the
# permissions CA signs the S/MIME documents itself, so its keyUsage includes digitalSignature.
set -eu

usage() {
  sed -n '2,30p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 64
}

OUT=""
CA_FROM=""
IDENTITIES="gateway control monitor operator state_publisher"
VALID_FROM="$(date -u +%Y%m%d)000000Z"
VALID_UNTIL=""
DOMAIN_MIN=0
DOMAIN_MAX=232
while [ $# -gt 0 ]; do
  case "$1" in
    --ca) CA_FROM="${2:?--ca needs a directory}"; shift 2 ;;
    --identities) IDENTITIES="${2:?--identities needs names}"; shift 2 ;;
    --valid-from) VALID_FROM="${2:?--valid-from needs a time}"; shift 2 ;;
    --valid-until) VALID_UNTIL="${2:?--valid-until needs a time}"; shift 2 ;;
    --domains) DOMAIN_MIN="${2%% *}"; DOMAIN_MAX="${2##* }"; shift 2 ;;
    -h|--help) usage ;;
    -*) echo "make-certs.sh: unknown option $1" >&2; usage ;;
    *) [ -z "$OUT" ] || { echo "make-certs.sh: one OUT_DIR only" >&2; usage; }; OUT="$1"; shift ;;
  esac
done
[ -n "$OUT" ] || usage
command -v openssl >/dev/null || { echo "make-certs.sh: openssl not found (apt-get install openssl)" >&2; exit 2; }

is_time() { echo "$1" | grep -Eq '^[0-9]{14}Z$'; }
is_time "$VALID_FROM" || { echo "make-certs.sh: --valid-from '$VALID_FROM' is not YYYYMMDDHHMMSSZ" >&2; exit 64; }
if [ -z "$VALID_UNTIL" ]; then
  y=$(echo "$VALID_FROM" | cut -c1-4)
  VALID_UNTIL="$((y + 2))$(echo "$VALID_FROM" | cut -c5-)"
fi
is_time "$VALID_UNTIL" || { echo "make-certs.sh: --valid-until '$VALID_UNTIL' is not YYYYMMDDHHMMSSZ" >&2; exit 64; }
[ "$VALID_FROM" \< "$VALID_UNTIL" ] || { echo "make-certs.sh: --valid-from must be before --valid-until" >&2; exit 64; }
for id in $IDENTITIES; do
  case "$id" in gateway|control|monitor|operator|state_publisher) ;; *)
    echo "make-certs.sh: unknown identity '$id' (gateway control monitor operator state_publisher)" >&2; exit 64 ;;
  esac
done

# YYYYMMDDHHMMSSZ -> YYYY-MM-DDTHH:MM:SS (the permissions document's dateTime, UTC).
iso() { echo "$1" | sed -E 's/^(....)(..)(..)(..)(..)(..)Z$/\1-\2-\3T\4:\5:\6/'; }

umask 077
mkdir -p "$OUT/ca" "$OUT/public"
chmod 700 "$OUT/ca"
chmod 755 "$OUT" "$OUT/public"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

cat > "$WORK/ca.cnf" <<CNF
[ ca ]
default_ca = hexapod_ca
[ hexapod_ca ]
database = \$ENV::CA_DB/index.txt
new_certs_dir = \$ENV::CA_DB/newcerts
serial = \$ENV::CA_DB/serial
default_md = sha256
policy = policy_hexapod
unique_subject = no
copy_extensions = none
email_in_dn = no
# Subject order C, O, CN; permissions name it in RFC 2253 order (CN=..,O=..,C=..).
[ policy_hexapod ]
countryName = supplied
organizationName = supplied
commonName = supplied
[ v3_ca ]
basicConstraints = critical, CA:true, pathlen:0
keyUsage = critical, digitalSignature, keyCertSign, cRLSign
subjectKeyIdentifier = hash
[ v3_identity ]
basicConstraints = critical, CA:false
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
[ req ]
distinguished_name = req_dn
prompt = no
[ req_dn ]
CNF

new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; chmod 600 "$1"; }
# ca NAME ARGS...: openssl ca with the database of CA NAME (identity_ca or permissions_ca).
ca() {
  name="$1"; shift
  export CA_DB="$WORK/$name"
  if [ ! -d "$CA_DB" ]; then mkdir "$CA_DB" "$CA_DB/newcerts"; : > "$CA_DB/index.txt"; openssl rand -hex 16 > "$CA_DB/serial"; fi
  openssl ca -batch -notext -config "$WORK/ca.cnf" "$@" 2>"$WORK/ca.log" || { cat "$WORK/ca.log" >&2; exit 1; }
}

if [ -n "$CA_FROM" ]; then
  for c in identity_ca permissions_ca; do
    [ -r "$CA_FROM/ca/$c.pem" ] && [ -r "$CA_FROM/ca/$c.key" ] || {
      echo "make-certs.sh: --ca $CA_FROM has no readable ca/$c.pem and ca/$c.key" >&2; exit 2; }
  done
  [ "$(cd "$CA_FROM" && pwd)" = "$(cd "$OUT" && pwd)" ] || cp "$CA_FROM"/ca/*_ca.pem "$CA_FROM"/ca/*_ca.key "$OUT/ca/"
else
  ca_from="$(date -u +%Y%m%d)000000Z"
  ca_until="$(( $(date -u +%Y) + 10 ))1231235959Z"
  # The CAs must cover the identities' validity; an older --valid-from moves their start back.
  [ "$VALID_FROM" \< "$ca_from" ] && ca_from="$VALID_FROM"
  [ "$ca_until" \< "$VALID_UNTIL" ] && ca_until="$VALID_UNTIL"
  for c in "identity_ca:Hexapod Identity CA" "permissions_ca:Hexapod Permissions CA"; do
    name="${c%%:*}"
    new_key "$OUT/ca/$name.key"
    openssl req -new -key "$OUT/ca/$name.key" -subj "/C=ES/O=Hexapod/CN=${c#*:}" -out "$WORK/$name.csr"
    ca "$name" -selfsign -keyfile "$OUT/ca/$name.key" -in "$WORK/$name.csr" -out "$OUT/ca/$name.pem" \
       -startdate "$ca_from" -enddate "$ca_until" -extensions v3_ca
  done
fi
chmod 644 "$OUT/ca/identity_ca.pem" "$OUT/ca/permissions_ca.pem"

for id in $IDENTITIES; do
  mkdir -p "$OUT/$id"
  chmod 755 "$OUT/$id"
  openssl req -new -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -keyout "$OUT/$id/$id.key" \
    -subj "/C=ES/O=Hexapod/CN=$id" -out "$WORK/$id.csr" 2>/dev/null
  chmod 600 "$OUT/$id/$id.key"
  ca identity_ca -cert "$OUT/ca/identity_ca.pem" -keyfile "$OUT/ca/identity_ca.key" -in "$WORK/$id.csr" \
     -out "$OUT/$id/$id.pem" -startdate "$VALID_FROM" -enddate "$VALID_UNTIL" -extensions v3_identity
  cp "$OUT/ca/identity_ca.pem" "$OUT/ca/permissions_ca.pem" "$OUT/$id/"
  chmod 644 "$OUT/$id/$id.pem" "$OUT/$id/identity_ca.pem" "$OUT/$id/permissions_ca.pem"
done

DOMAINS="<domains><id_range><min>$DOMAIN_MIN</min><max>$DOMAIN_MAX</max></id_range></domains>"

cat > "$OUT/public/governance.xml" <<GOV
<?xml version="1.0" encoding="UTF-8"?>
<!-- hexapod-dds governance: only participants authenticated by the identity CA join; discovery,
     liveliness and every topic's data and metadata are encrypted (AES-GCM); every read and write is
     checked against the participant's permissions (signed by the permissions CA). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $DOMAINS
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
GOV

# DDS topic names of the ROS topics: rt/<namespace>/<topic>; /diagnostics, /tf and /tf_static are absolute.
topics() { for t in "$@"; do case "$t" in diagnostics|tf|tf_static) echo "<topic>rt/$t</topic>" ;; *) echo "<topic>rt/*/$t</topic>" ;; esac; done; }
rule() {  # rule "publish topics" "subscribe topics"
  echo "      <allow_rule>"
  echo "        $DOMAINS"
  [ -z "$1" ] || { echo "        <publish><topics>"; topics $1 | sed 's/^/          /'; echo "        </topics></publish>"; }
  [ -z "$2" ] || { echo "        <subscribe><topics>"; topics $2 | sed 's/^/          /'; echo "        </topics></subscribe>"; }
  echo "      </allow_rule>"
}
VIEW_TOPICS="robot_description tf tf_static stability_markers"  # hexapod_state_publisher's
ALL_TOPICS="joint_states imu joint_commands stability gait_state gateway_status diagnostics sim_truth $VIEW_TOPICS"
grant() {  # grant NAME "publish" "subscribe"
  subject="$(openssl x509 -in "$OUT/$1/$1.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
  echo "    <grant name=\"$1\">"
  echo "      <subject_name>$subject</subject_name>"
  echo "      <validity><not_before>$(iso "$VALID_FROM")</not_before><not_after>$(iso "$VALID_UNTIL")</not_after></validity>"
  rule "$2" "$3"
  echo "      <default>DENY</default>"
  echo "    </grant>"
}
# permissions NAME "publish" "subscribe": the document of one identity, with its one grant.
permissions() {
  {
    cat <<PERM
<?xml version="1.0" encoding="UTF-8"?>
<!-- hexapod-dds permissions of '$1': what it may publish and subscribe; anything else is denied. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
PERM
    grant "$1" "$2" "$3"
    echo "  </permissions>"
    echo "</dds>"
  } > "$OUT/public/permissions_$1.xml"
}
sign() {  # sign XML P7S: S/MIME signed by the permissions CA itself
  openssl smime -sign -text -in "$1" -out "$2" -signer "$OUT/ca/permissions_ca.pem" -inkey "$OUT/ca/permissions_ca.key"
  chmod 644 "$2"
}
for id in $IDENTITIES; do
  case "$id" in
    gateway) permissions gateway "joint_states imu gateway_status diagnostics sim_truth" "joint_commands gait_state" ;;
    control) permissions control "joint_commands stability gait_state diagnostics" "joint_states imu gateway_status gait_command cmd_vel" ;;
    monitor) permissions monitor "" "$ALL_TOPICS" ;;
    operator) permissions operator "gait_command cmd_vel" "$ALL_TOPICS" ;;
    state_publisher) permissions state_publisher "$VIEW_TOPICS" "joint_states imu stability" ;;
  esac
  sign "$OUT/public/governance.xml" "$OUT/$id/governance.p7s"
  sign "$OUT/public/permissions_$id.xml" "$OUT/$id/permissions.p7s"
done
chmod 644 "$OUT"/public/*.xml
echo "make-certs.sh: $OUT: identity CA and permissions CA (keys in $OUT/ca/, keep them off the robot);" \
  "$(echo $IDENTITIES | sed 's/ /, /g') in $OUT/<name>/ (valid $VALID_FROM to $VALID_UNTIL)"
