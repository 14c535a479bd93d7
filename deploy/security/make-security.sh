#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Makes everything the `secure` profile needs (DDS Security: PKI-DH authentication, Access-Permissions,
# AES-GCM-GMAC encryption), with openssl:
#   DIR/ca.pem, DIR/ca.key              a CA (ECDSA P-256), self-signed; it is both the identity CA
#                                       and the permissions CA
#   DIR/IDENTITY/cert.pem, key.pem      the identities (subject CN=hk-IDENTITY,O=homeokinesis-dds),
#                                       signed by the CA: monitor and operator, and either
#                                       plant and controller (any robot), or with --robots a,b,...
#                                       plant-a, controller-a, plant-b, ... (each only its robot);
#                                       with --fleet NAME=ROBOTS also plant.NAME and
#                                       controller.NAME, granted every robot of ROBOTS (a fleet
#                                       daemon's, hk-plant/hk-controller --robots ROBOTS; the dot
#                                       is in no robot name, so no robot's daemon picks it up)
#   DIR/governance.p7s                  governance.xml of this folder, signed by the CA
#   DIR/permissions.p7s                 one grant per identity (DIR/permissions.xml), signed
# Each robot's samples live in the DDS partition named for it; the grants name topics and
# partitions: plant-a writes hk/sensors, hk/pose, hk/health and reads hk/motors in partition a
# only; controller-a writes hk/motors, hk/state, hk/param_status, hk/health and reads hk/sensors,
# hk/params in partition a only; the monitor reads every hk/ topic and writes hk/monitor_report and
# hk/health; the operator writes hk/params (the only identity that may) and reads every hk/ topic.
# The monitor and the operator may use every robot ("*"), or those of --monitor-robots and
# --operator-robots (such a monitor runs with --robot R, one robot each).
# The daemons find DIR through HK_SECURITY_DIR and their identity through their kind and robot
# (plant-ROBOT if DIR has it, else plant; hk-param is the operator); HK_IDENTITY overrides it
# (a fleet daemon runs with HK_IDENTITY=plant.NAME or controller.NAME).
# ROBOTS of --fleet is a list a,b,c or PREFIX:N (PREFIX-0 ... PREFIX-(N-1), numbered with as many
# digits as N - 1 has, as the daemons' --robots); --fleet may be given more than once.
# Keys are written mode 0600.
# Usage: deploy/security/make-security.sh [--out DIR] [--days N] [--robots a,b,...]
#          [--fleet NAME=ROBOTS ...] [--monitor-robots a,b,...] [--operator-robots a,b,...]
#          [--force]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=out/security
days=3650
force=0
robots=
fleets=()
monitor_robots='*'
operator_robots='*'
usage() { sed -n '3,31p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case $1 in
    --out) out=${2:?--out needs a directory}; shift 2 ;;
    --days) days=${2:?--days needs a number}; shift 2 ;;
    --robots) robots=${2:?--robots needs a comma-separated list of robot names}; shift 2 ;;
    --fleet) fleets+=("${2:?--fleet needs NAME=ROBOTS}"); shift 2 ;;
    --monitor-robots) monitor_robots=${2:?--monitor-robots needs robot names}; shift 2 ;;
    --operator-robots) operator_robots=${2:?--operator-robots needs robot names}; shift 2 ;;
    --force) force=1; shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "make-security.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case $days in
  '' | *[!0-9]* | 0) echo "make-security.sh: --days must be a positive whole number, not '$days'" >&2; exit 2 ;;
esac
# A list of robot names ([A-Za-z0-9_-]{1,31}, as common/src/robot_name.cpp), or "*" for every robot.
check_robots() {
  local flag=$1 list=$2 name
  [ "$list" = '*' ] && [ "$flag" != --robots ] && return 0
  IFS=, read -r -a names <<< "$list"
  [ ${#names[@]} -gt 0 ] || { echo "make-security.sh: $flag: no robot names" >&2; exit 2; }
  for name in "${names[@]}"; do
    if ! [[ $name =~ ^[A-Za-z0-9_-]{1,31}$ ]]; then
      echo "make-security.sh: $flag: '$name' is not a robot name ([A-Za-z0-9_-], 1 to 31 characters)" >&2
      exit 2
    fi
  done
}
[ -z "$robots" ] || check_robots --robots "$robots"
# --fleet NAME=ROBOTS: sets fleet_name and fleet_robots (a comma-separated list), or exits 2.
expand_fleet() {
  local spec=$1 prefix count last digits i
  fleet_name=${spec%%=*}
  fleet_robots=${spec#*=}
  if [ "$fleet_name" = "$spec" ] || ! [[ $fleet_name =~ ^[A-Za-z0-9_-]{1,31}$ ]]; then
    echo "make-security.sh: --fleet '$spec': NAME=ROBOTS with NAME a robot name ([A-Za-z0-9_-], 1 to 31 characters)" >&2
    exit 2
  fi
  if [[ $fleet_robots =~ ^([A-Za-z0-9_-]+):([0-9]{1,3})$ ]]; then
    prefix=${BASH_REMATCH[1]}
    count=$((10#${BASH_REMATCH[2]}))
    if [ "$count" -lt 1 ] || [ "$count" -gt 256 ]; then
      echo "make-security.sh: --fleet $fleet_name: $count robots (1 to 256)" >&2
      exit 2
    fi
    last=$((count - 1))
    digits=${#last}
    fleet_robots=
    for ((i = 0; i < count; i++)); do
      fleet_robots+=${fleet_robots:+,}$(printf '%s-%0*d' "$prefix" "$digits" "$i")
    done
  fi
  check_robots "--fleet $fleet_name" "$fleet_robots"
}
check_robots --monitor-robots "$monitor_robots"
check_robots --operator-robots "$operator_robots"
command -v openssl > /dev/null || { echo "make-security.sh: openssl is missing (apt-get install openssl)" >&2; exit 1; }
if [ -e "$out/ca.key" ] && [ $force -eq 0 ]; then
  echo "make-security.sh: $out already holds a CA; --force makes a new one (every identity changes)" >&2
  exit 1
fi
subject() { echo "/O=homeokinesis-dds/CN=$1"; }
new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2> /dev/null; }

# Identities: NAME PARTITIONS (comma-separated) KIND.
identities=("monitor $monitor_robots monitor" "operator $operator_robots operator")
if [ -z "$robots" ]; then
  identities+=("plant * plant" "controller * controller")
else
  IFS=, read -r -a robot_list <<< "$robots"
  for r in "${robot_list[@]}"; do identities+=("plant-$r $r plant" "controller-$r $r controller"); done
fi
for spec in ${fleets[@]+"${fleets[@]}"}; do
  expand_fleet "$spec"
  for entry in "${identities[@]}"; do
    read -r identity _ <<< "$entry"
    if [ "$identity" = "plant.$fleet_name" ]; then
      echo "make-security.sh: --fleet $fleet_name: given twice" >&2
      exit 2
    fi
  done
  identities+=("plant.$fleet_name $fleet_robots plant" "controller.$fleet_name $fleet_robots controller")
done
mkdir -p "$out"
umask 077
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# --force: the identities of an earlier run go (their certificates name the old CA). Only folders
# with an identity's name and a cert.pem, never a symbolic link, and only their key and cert.
if [ $force -eq 1 ]; then
  for d in "$out"/monitor "$out"/operator "$out"/plant "$out"/controller "$out"/plant-* "$out"/controller-* \
    "$out"/plant.* "$out"/controller.*; do
    if [ -d "$d" ] && [ ! -L "$d" ] && [ -f "$d/cert.pem" ]; then
      rm -f "$d/cert.pem" "$d/key.pem"
      rmdir "$d" 2> /dev/null || true
    fi
  done
fi

new_key "$out/ca.key"
openssl req -x509 -new -key "$out/ca.key" -sha256 -days "$days" -subj "$(subject 'homeokinesis-dds CA')" \
  -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
  -out "$out/ca.pem"
printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' > "$work/identity.ext"
for entry in "${identities[@]}"; do
  read -r identity _ _ <<< "$entry"
  mkdir -p "$out/$identity"
  new_key "$out/$identity/key.pem"
  openssl req -new -key "$out/$identity/key.pem" -subj "$(subject "hk-$identity")" -out "$work/$identity.csr"
  openssl x509 -req -in "$work/$identity.csr" -CA "$out/ca.pem" -CAkey "$out/ca.key" -set_serial "0x$(openssl rand -hex 8)" \
    -days "$days" -sha256 -extfile "$work/identity.ext" -out "$out/$identity/cert.pem" 2> /dev/null
  openssl verify -CAfile "$out/ca.pem" "$out/$identity/cert.pem" > /dev/null
done

not_before=$(date -u -d '-1 hour' +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
# topics "T1 T2 ...": read, not word-split, so that hk/* is never a file glob.
topics() {
  local t list
  read -r -a list <<< "$1"
  for t in "${list[@]}"; do printf '<topic>%s</topic>' "$t"; done
}
partitions() {
  local p
  IFS=, read -r -a names <<< "$1"
  for p in "${names[@]}"; do printf '<partition>%s</partition>' "$p"; done
}
# grant NAME PARTITIONS "PUBLISHED TOPICS" "SUBSCRIBED TOPICS"
grant() {
  local parts
  parts="<partitions>$(partitions "$2")</partitions>"
  cat << GRANT
    <grant name="hk-$1">
      <subject_name>CN=hk-$1,O=homeokinesis-dds</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish><topics>$(topics "$3")</topics>$parts</publish>
        <subscribe><topics>$(topics "$4")</topics>$parts</subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
GRANT
}
{
  cat << 'HEAD'
<?xml version="1.0" encoding="UTF-8"?>
<!-- homeokinesis-dds permissions (DDS Security 1.1, builtin Access-Permissions plugin), made by
     deploy/security/make-security.sh: one grant per identity, by topic and by partition (a robot's
     samples live in the partition named for it); whatever a grant does not allow is denied. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
HEAD
  for entry in "${identities[@]}"; do
    read -r identity parts kind <<< "$entry"
    case $kind in
      plant) grant "$identity" "$parts" "hk/sensors hk/pose hk/health" "hk/motors" ;;
      controller) grant "$identity" "$parts" "hk/motors hk/state hk/param_status hk/health" "hk/sensors hk/params" ;;
      monitor) grant "$identity" "$parts" "hk/monitor_report hk/health" "hk/*" ;;
      operator) grant "$identity" "$parts" "hk/params" "hk/*" ;;
    esac
  done
  printf '  </permissions>\n</dds>\n'
} > "$out/permissions.xml"
cp "$here/governance.xml" "$out/governance.xml"
for doc in governance permissions; do
  openssl smime -sign -text -in "$out/$doc.xml" -signer "$out/ca.pem" -inkey "$out/ca.key" -out "$out/$doc.p7s"
  openssl smime -verify -in "$out/$doc.p7s" -CAfile "$out/ca.pem" -out /dev/null 2> /dev/null ||
    { echo "make-security.sh: the signature of $doc.p7s does not verify" >&2; exit 1; }
done
# Only what this run wrote is made readable (keys stay 0600).
chmod 0644 "$out/ca.pem" "$out"/governance.* "$out"/permissions.*
chmod 0755 "$out"
for entry in "${identities[@]}"; do
  read -r identity _ <<< "$entry"
  chmod 0755 "$out/$identity"
  chmod 0644 "$out/$identity/cert.pem"
done
names=$(for entry in "${identities[@]}"; do read -r identity _ <<< "$entry"; printf '%s ' "$identity"; done)
echo "make-security.sh: CA, identities (${names% }), governance and permissions in $out" \
  "(valid until $not_after UTC); use them with --profile secure and HK_SECURITY_DIR=$(cd "$out" && pwd)"
