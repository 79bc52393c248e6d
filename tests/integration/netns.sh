#!/bin/sh
# Network namespaces as test_integration_netns builds them, for trying the
# service by hand, and cleanup of namespaces a killed test left behind.
#
#   sh tests/integration/netns.sh up NAME     # NAME-server (10.231.57.1), NAME-a (.2), NAME-b (.3)
#   sh tests/integration/netns.sh down NAME
#   sh tests/integration/netns.sh cleanup     # strider-test-PID-* of test processes no longer running
#   ip netns exec NAME-server strider-server --db x.db --listen 10.231.57.1:7000 --token-file tok
#
# Needs root and iproute2. Addresses exist only inside these namespaces.
set -eu
cmd=${1:-}
case "$cmd" in
  up)
    n=$2
    for ns in "$n-server" "$n-a" "$n-b"; do ip netns add "$ns"; ip -n "$ns" link set lo up; done
    ip -n "$n-server" link add br0 type bridge
    ip -n "$n-server" addr add 10.231.57.1/24 dev br0
    ip -n "$n-server" link set br0 up
    i=2
    for side in a b; do
      ip -n "$n-server" link add "s${side}0" type veth peer name "s${side}1" netns "$n-$side"
      ip -n "$n-server" link set "s${side}0" master br0
      ip -n "$n-server" link set "s${side}0" up
      ip -n "$n-$side" addr add "10.231.57.$i/24" dev "s${side}1"
      ip -n "$n-$side" link set "s${side}1" up
      i=$((i + 1))
    done
    ;;
  down)
    n=$2
    for ns in "$n-server" "$n-a" "$n-b"; do ip netns del "$ns" 2>/dev/null || true; done
    ;;
  cleanup)
    for ns in $(ip netns list | awk '{print $1}' | grep '^strider-test-[0-9]*-' || true); do
      pid=$(echo "$ns" | sed 's/^strider-test-\([0-9]*\)-.*/\1/')
      if ! kill -0 "$pid" 2>/dev/null; then ip netns del "$ns" && echo "deleted $ns"; fi
    done
    ;;
  *)
    echo "usage: $0 up NAME | down NAME | cleanup" >&2
    exit 2
    ;;
esac
