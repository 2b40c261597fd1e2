#!/usr/bin/env bash
# DDS Security material of one roadfleet fleet, into a run directory (never committed):
#   tools/security/make_certs.sh OUT_DIR [--days N] [--org NAME]
# Creates with openssl
#   OUT_DIR/identity_ca.pem       identity CA (ECDSA P-256, self-signed): trusted by PKI-DH
#   OUT_DIR/permissions_ca.pem    permissions CA (ECDSA P-256): signs governance and permissions
#   OUT_DIR/governance.p7s        config/dds/security/governance.xml, S/MIME-signed
#   OUT_DIR/<role>/cert.pem, key.pem, permissions.p7s   for each role of
#                                 config/dds/security/permissions/<role>.xml
# (the CA keys stay in OUT_DIR/private/; keys are mode 600). Participants find the files
# through dds.yaml `security.dir` or ROADFLEET_DDS_SECURITY_DIR (libs/transport config.h).
# Run it again with another OUT_DIR for an independent fleet (tests use one as an intruder
# whose certificates this fleet does not trust).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
templates=$root/config/dds/security
out="" days=365 org=roadfleet
while [[ $# -gt 0 ]]; do
  case $1 in
    --days) days=$2; shift 2 ;;
    --org) org=$2; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    -*) echo "make_certs.sh: unknown option $1" >&2; exit 2 ;;
    *) [[ -z $out ]] || { echo "make_certs.sh: one OUT_DIR only" >&2; exit 2; }; out=$1; shift ;;
  esac
done
[[ -n $out ]] || { echo "usage: make_certs.sh OUT_DIR [--days N] [--org NAME]" >&2; exit 2; }
[[ $days =~ ^[0-9]+$ && $days -ge 1 ]] || { echo "make_certs.sh: --days: expected a whole number >= 1, got '$days'" >&2; exit 2; }
[[ $org =~ ^[A-Za-z0-9._-]+$ ]] || { echo "make_certs.sh: --org: expected letters, digits, . _ -, got '$org'" >&2; exit 2; }
command -v openssl > /dev/null || { echo "make_certs.sh: openssl not found (tools/setup.sh installs it)" >&2; exit 1; }

umask 077
mkdir -p "$out/private"
out=$(cd "$out" && pwd)
log=$out/private/openssl.log
: > "$log"
ossl() { openssl "$@" >> "$log" 2>&1 || { echo "make_certs.sh: openssl $1 failed (log: $log)" >&2; tail -n 5 "$log" >&2; exit 1; }; }
# ECDSA P-256 / SHA-256: what the Fast DDS builtin PKI-DH examples use.
new_key() { ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1"; }
# digitalSignature too: the permissions CA is the S/MIME signer of governance and permissions.
new_ca() {  # new_ca NAME CN
  new_key "$out/private/$1_key.pem"
  ossl req -x509 -new -sha256 -key "$out/private/$1_key.pem" -days "$days" -subj "/O=$org/CN=$2" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$out/$1.pem"
}
sign() {  # sign IN OUT: S/MIME (text/plain part + detached signature), as Fast DDS and the spec expect
  ossl smime -sign -text -in "$1" -out "$2" -signer "$out/permissions_ca.pem" -inkey "$out/private/permissions_ca_key.pem"
}

new_ca identity_ca "$org identity CA"
new_ca permissions_ca "$org permissions CA"
cp "$templates/governance.xml" "$out/governance.xml"
sign "$out/governance.xml" "$out/governance.p7s"

not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
roles=()
for tmpl in "$templates"/permissions/*.xml; do
  role=$(basename "$tmpl" .xml)
  dir=$out/$role
  mkdir -p "$dir"
  new_key "$dir/key.pem"
  ossl req -new -sha256 -key "$dir/key.pem" -subj "/O=$org/CN=$role" -out "$out/private/$role.csr"
  ossl x509 -req -sha256 -in "$out/private/$role.csr" -CA "$out/identity_ca.pem" \
    -CAkey "$out/private/identity_ca_key.pem" -CAcreateserial -CAserial "$out/private/identity_ca.srl" \
    -days "$days" -out "$dir/cert.pem"
  # The grant's subject as the certificate states it (RFC 2253: CN=<role>,O=<org>).
  subject=$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  sed -e "s|@SUBJECT_NAME@|$subject|" -e "s|@NOT_BEFORE@|$not_before|" -e "s|@NOT_AFTER@|$not_after|" \
    "$tmpl" > "$dir/permissions.xml"
  grep -q '@[A-Z_]*@' "$dir/permissions.xml" && { echo "make_certs.sh: $tmpl: unfilled placeholder" >&2; exit 1; }
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  roles+=("$role")
done
chmod 644 "$out"/*.pem "$out"/*.p7s "$out"/*/cert.pem "$out"/*/permissions.p7s 2>/dev/null || true
echo "DDS Security material in $out: CAs of '$org', governance, roles ${roles[*]} (valid $days days)"
