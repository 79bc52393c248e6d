#!/usr/bin/env bash
# Fails when a source file includes a module or a third-party library its
# layer may not use (tests/layering/layers.txt). Usage: check_layers.sh ROOT
set -euo pipefail
root=$1
layers=$(dirname "$0")/layers.txt

declare -A allowed  # module -> space-separated closure of modules it may include
declare -A external # module -> third-party libraries it may include
declare -a order
line_no=0
fail=0
while IFS= read -r line; do
  line_no=$((line_no + 1))
  line=${line%%#*}
  [[ -z ${line//[[:space:]]/} ]] && continue
  deps_part=${line%%|*}
  ext_part=""
  [[ $line == *"|"* ]] && ext_part=${line#*|}
  read -r module deps <<<"$deps_part"
  closure="$module"
  for dep in $deps; do
    if [[ -z ${allowed[$dep]+x} ]]; then
      echo "layers.txt:$line_no: $module lists $dep, which is not declared on an earlier line" >&2
      fail=1
      continue
    fi
    closure="$closure ${allowed[$dep]}"
  done
  allowed[$module]=$(tr ' ' '\n' <<<"$closure" | sort -u | tr '\n' ' ')
  external[$module]=$(echo $ext_part)
  order+=("$module")
done <"$layers"

# The module a path belongs to: common/X and server/X by their folder,
# server/*.cpp to "server", client/ and cli/ as a whole.
# Sets REPLY (no subshell: this runs for every include).
module_of() {
  local first=${1%%/*} rest=${1#*/}
  if [[ ($first == common || $first == server) && $rest == */* ]]; then
    REPLY="$first/${rest%%/*}"
  else
    REPLY=$first
  fi
}

# Sets REPLY to the third-party library of a system include, or to nothing
# for the C and C++ libraries.
library_of() {
  case $1 in
    ode/*) REPLY=ode ;;
    sqlite3.h) REPLY=sqlite ;;
    pugixml.hpp) REPLY=pugixml ;;
    boost/*) REPLY=boost ;;
    Eigen/*) REPLY=eigen ;;
    nlohmann/*) REPLY=nlohmann ;;
    CLI/*) REPLY=cli11 ;;
    openssl/*) REPLY=openssl ;;
    gtest/*|gmock/*) REPLY=gtest ;;
    *) REPLY="" ;;
  esac
}

cd "$root"
mapfile -t files < <(find common server client cli \( -name '*.cpp' -o -name '*.hpp' \) | sort)
if [[ ${#files[@]} -eq 0 ]]; then
  echo "no source files found under $root" >&2
  exit 1
fi
for file in "${files[@]}"; do
  module_of "$file"
  if [[ -z ${allowed[$REPLY]+x} ]]; then
    echo "$file: module $REPLY is not declared in tests/layering/layers.txt" >&2
    fail=1
  fi
done
checked=${#files[@]}
# One grep over every file: FILE:LINE:TEXT per include.
while IFS=: read -r file num text; do
  module_of "$file"
  module=$REPLY
  [[ -z ${allowed[$module]+x} ]] && continue  # reported above
  if [[ $text =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*\"([^\"]+)\" ]]; then
    target=${BASH_REMATCH[1]}
    [[ $target != */* ]] && continue  # a generated file next to the target
    module_of "$target"
    if [[ " ${allowed[$module]} " != *" $REPLY "* ]]; then
      echo "$file:$num: $module may not include $target ($REPLY is not below it in tests/layering/layers.txt)" >&2
      fail=1
    fi
  elif [[ $text =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*\<([^\>]+)\> ]]; then
    header=${BASH_REMATCH[1]}
    library_of "$header"
    if [[ -n $REPLY && " ${external[$module]} " != *" $REPLY "* ]]; then
      echo "$file:$num: $module may not include <$header> ($REPLY is not listed for it in tests/layering/layers.txt)" >&2
      fail=1
    fi
  fi
done < <(grep -Hn '^[[:space:]]*#[[:space:]]*include' "${files[@]}")

[[ $fail -eq 0 ]] && echo "layering: $checked files follow tests/layering/layers.txt"
exit $fail

