#!/usr/bin/env bash
# check_layers.sh on the fixture tree must fail with exactly these reports.
set -uo pipefail
here=$(dirname "$0")
out=$(bash "$here/check_layers.sh" "$1" 2>&1)
status=$?
expected='cli/undeclared_module.cpp:2: cli may not include plugins/extra.hpp (plugins is not below it in tests/layering/layers.txt)
client/uses_ode.cpp:2: client may not include <ode/ode.h> (ode is not listed for it in tests/layering/layers.txt)
common/core/reaches_up.hpp:3: common/core may not include server/store/store.hpp (server/store is not below it in tests/layering/layers.txt)'
if [[ $status -eq 0 ]]; then
  echo "check_layers.sh passed a tree with violations:"; echo "$out"; exit 1
fi
if [[ $(sort <<<"$out") != "$expected" ]]; then
  echo "check_layers.sh reported:"; echo "$out"; echo "expected:"; echo "$expected"; exit 1
fi
echo "layering: the checker reports each of the 3 fixture violations"
