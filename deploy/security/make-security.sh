#!/usr/bin/env bash
# Makes everything the `secure` profile needs (DDS Security: PKI-DH authentication, Access-Permissions,
# AES-GCM-GMAC encryption), with openssl:
#   DIR/ca.pem, DIR/ca.key              a CA (ECDSA P-256), self-signed; it is both the identity CA
#                                       and the permissions CA
#   DIR/IDENTITY/cert.pem, key.pem      one identity per daemon and one for the operator:
#                                       plant, controller, monitor, operator (subject
#                                       CN=hk-IDENTITY,O=homeokinesis-dds), signed by the CA
#   DIR/governance.p7s                  governance.xml of this folder, signed by the CA
#   DIR/permissions.p7s                 permissions.xml.in with the validity filled in, signed
# The daemons find DIR through HK_SECURITY_DIR and their identity through their kind (hk-param is
# the operator); HK_IDENTITY overrides the identity. Keys are written mode 0600.
# Usage: deploy/security/make-security.sh [--out DIR] [--days N] [--force]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=out/security
days=3650
force=0
usage() { sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case $1 in
    --out) out=${2:?--out needs a directory}; shift 2 ;;
    --days) days=${2:?--days needs a number}; shift 2 ;;
    --force) force=1; shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "make-security.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case $days in
  '' | *[!0-9]* | 0) echo "make-security.sh: --days must be a positive whole number, not '$days'" >&2; exit 2 ;;
esac
command -v openssl > /dev/null || { echo "make-security.sh: openssl is missing (apt-get install openssl)" >&2; exit 1; }
if [ -e "$out/ca.key" ] && [ $force -eq 0 ]; then
  echo "make-security.sh: $out already holds a CA; --force makes a new one (every identity changes)" >&2
  exit 1
fi
mkdir -p "$out"
umask 077
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
subject() { echo "/O=homeokinesis-dds/CN=$1"; }
new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2> /dev/null; }

new_key "$out/ca.key"
openssl req -x509 -new -key "$out/ca.key" -sha256 -days "$days" -subj "$(subject 'homeokinesis-dds CA')" \
  -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
  -out "$out/ca.pem"
printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' > "$work/identity.ext"
for identity in plant controller monitor operator; do
  mkdir -p "$out/$identity"
  new_key "$out/$identity/key.pem"
  openssl req -new -key "$out/$identity/key.pem" -subj "$(subject "hk-$identity")" -out "$work/$identity.csr"
  openssl x509 -req -in "$work/$identity.csr" -CA "$out/ca.pem" -CAkey "$out/ca.key" -set_serial "0x$(openssl rand -hex 8)" \
    -days "$days" -sha256 -extfile "$work/identity.ext" -out "$out/$identity/cert.pem" 2> /dev/null
  openssl verify -CAfile "$out/ca.pem" "$out/$identity/cert.pem" > /dev/null
done

not_before=$(date -u -d '-1 hour' +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
cp "$here/governance.xml" "$out/governance.xml"
sed -e "s/@NOT_BEFORE@/$not_before/g" -e "s/@NOT_AFTER@/$not_after/g" "$here/permissions.xml.in" > "$out/permissions.xml"
for doc in governance permissions; do
  openssl smime -sign -text -in "$out/$doc.xml" -signer "$out/ca.pem" -inkey "$out/ca.key" -out "$out/$doc.p7s"
  openssl smime -verify -in "$out/$doc.p7s" -CAfile "$out/ca.pem" -out /dev/null 2> /dev/null ||
    { echo "make-security.sh: the signature of $doc.p7s does not verify" >&2; exit 1; }
done
chmod 0644 "$out"/*.pem "$out"/*/cert.pem "$out"/*.p7s "$out"/*.xml
chmod 0755 "$out" "$out"/*/
echo "make-security.sh: CA, identities (plant controller monitor operator), governance and permissions in $out" \
  "(valid until $not_after UTC); use them with --profile secure and HK_SECURITY_DIR=$(cd "$out" && pwd)"
