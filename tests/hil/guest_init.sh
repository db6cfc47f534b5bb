#!/bin/sh
# /init of the vcan HIL guest (busybox, can-utils, a static mu_ecu). Everything it reports goes to the
# serial console, the capture between markers, because the guest has no disk; it powers off at the end.
# /hil/hil.conf sets ECU_SECONDS (how long mu_ecu runs).

/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
. /hil/hil.conf

fail() {
  echo "HIL-FAIL: $*"
  poweroff -f
}

# can-dev before vcan, can before can-raw (the modules' "depends=").
for module in can can-raw can-dev vcan; do
  insmod /lib/modules/$module.ko || fail "insmod $module"
done
ip link add dev vcan0 type vcan || fail "ip link add dev vcan0 type vcan"
# busybox ip has no txqueuelen; canplayer sends due frames back to back (docs/background.md 3.2).
ifconfig vcan0 txqueuelen 1000 || fail "ifconfig vcan0 txqueuelen"
ip link set up vcan0 || fail "ip link set up vcan0"
echo "HIL: kernel $(uname -r), vcan0 up"

candump -L vcan0 > /tmp/capture.log &
candump_pid=$!
# Real-time priority: canplayer, candump and the serial console share the one emulated CPU.
mu_ecu --can vcan0 --duration "$ECU_SECONDS" --rt-priority 50 2> /tmp/ecu.txt &
ecu_pid=$!
# The ECU's first-reception window is 200 ms: start the traffic well inside it.
sleep 0.1
sh /hil/inject.sh &
canplayer -I /hil/scenario.log vcan0=can0 || echo "HIL-FAIL: canplayer exit $?"
wait $ecu_pid
echo "HIL: mu_ecu exit $?"
sleep 0.2
kill $candump_pid

echo "HIL-CAPTURE-BEGIN"
cat /tmp/capture.log
echo "HIL-CAPTURE-END"
echo "HIL-ECU-BEGIN"
cat /tmp/ecu.txt
echo "HIL-ECU-END"
poweroff -f
