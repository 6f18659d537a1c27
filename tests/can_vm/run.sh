#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A real SocketCAN round trip: this host's kernel has no CAN, so boot Debian's linux-image-amd64 with
# a busybox initramfs under qemu-system-x86_64 (TCG), load can / can-raw / can-dev / vcan, create
# vcan0 (classic MTU) and vcan1 (CAN FD MTU), and in each run the project's statically linked sender
# (can_vm_node, the library's SocketCAN writer) while candump receives. The interface is taken
# down mid-run twice: by the sender itself (SIOCSIFFLAGS, deterministic) and by `ip link set down`
# from the init script while the sender runs. The console output is split on the host and
# check_dump.py compares candump's log with what the writer reported sent and decodes it with the DBC.
#
#   run.sh BUILD_DIR NODE_BIN PYTHON
# Cache: build/can-vm (kernel package, unpacked kernel and modules). Exit 77 only where
# qemu-system-x86_64 is absent.
set -euo pipefail
build="$(cd "$1" && pwd)"; node="$2"; py="$3"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root_dir="$(cd "$here/../.." && pwd)"
if ! command -v qemu-system-x86_64 >/dev/null; then
  echo "SKIPPED: qemu-system-x86_64 not found (apt-get install qemu-system-x86; tools/scripts/install-deps.sh does)"
  [ -z "${GOOD_NO_SKIP:-}" ] || { echo "FAIL: GOOD_NO_SKIP is set"; exit 1; }
  exit 77
fi
for t in busybox candump; do
  command -v "$t" >/dev/null || { echo "FAIL: $t not found (tools/scripts/install-deps.sh installs busybox-static, can-utils)"; exit 1; }
done
# the kernel package and the unpacked kernel are shared by every build folder (build/can-vm); the
# initramfs (which holds this build's sender) lives in BUILD_DIR/can-vm
kcache="$root_dir/build/can-vm"
cache="$build/can-vm"
mkdir -p "$kcache/deb" "$cache"
deb="$(ls "$kcache"/deb/linux-image-6.1*-amd64_*.deb 2>/dev/null | head -n1 || true)"
if [ -z "$deb" ]; then
  # the kernel package that Debian's linux-image-amd64 points at
  pkg="$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-6/{print $2; exit}')"
  [ -n "$pkg" ] || { echo "FAIL: no linux-image-6.1*-amd64 known to apt (apt-get update?)"; exit 1; }
  echo "downloading $pkg into $kcache/deb"
  chmod 777 "$kcache/deb"
  ( cd "$kcache/deb" && apt-get download "$pkg" >/dev/null )
  deb="$(ls "$kcache"/deb/linux-image-6.1*-amd64_*.deb | head -n1)"
fi
kroot="$kcache/kernel"
if [ ! -f "$kroot/.done" ] || [ "$deb" -nt "$kroot/.done" ]; then
  rm -rf "$kroot"; mkdir -p "$kroot"
  dpkg-deb -x "$deb" "$kroot"
  touch "$kroot/.done"
fi
vmlinuz="$(ls "$kroot"/boot/vmlinuz-* | head -n1)"
mods="$(ls -d "$kroot"/lib/modules/* | head -n1)"

# the initramfs: busybox, iproute2's ip and candump with their libraries, the modules, the sender
ird="$cache/initramfs"
rm -rf "$ird"; mkdir -p "$ird"/{bin,sbin,lib,lib64,proc,sys,dev,tmp,mod}
cp "$(command -v busybox)" "$ird/bin/busybox"
for a in sh mount insmod sleep cat echo kill poweroff sync grep; do ln -s busybox "$ird/bin/$a"; done
for b in /bin/ip "$(command -v candump)"; do
  cp "$b" "$ird/bin/"
  for l in $(ldd "$b" | awk '/=>/{print $3} /ld-linux/{print $1}'); do
    d="$ird$(dirname "$l")"; mkdir -p "$d"; cp -L "$l" "$d/"
  done
done
cp "$mods/kernel/net/can/can.ko" "$mods/kernel/net/can/can-raw.ko" "$mods/kernel/drivers/net/can/dev/can-dev.ko" \
   "$mods/kernel/drivers/net/can/vcan.ko" "$ird/mod/"
cp "$node" "$ird/bin/can_vm_node"
cat > "$ird/init" <<'EOF'
#!/bin/sh
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
for m in can can-raw can-dev vcan; do insmod /mod/$m.ko || echo "VM insmod $m failed"; done
ip link add dev vcan0 type vcan && ip link set vcan0 mtu 16 && ip link set vcan0 up  # vcan defaults to the FD MTU
ip link add dev vcan1 type vcan && ip link set vcan1 mtu 72 && ip link set vcan1 up
run() { # name iface node-args...
  name=$1; ifc=$2; shift 2
  candump -D -L "$ifc" > /tmp/$name.dump & cd=$!
  sleep 0.3
  /bin/can_vm_node "$ifc" "$@" > /tmp/$name.node; echo "VM $name node exit $?"
  sleep 0.3; kill -INT $cd; wait $cd
  echo "===BEGIN $name.dump"; cat /tmp/$name.dump; echo "===END"
  echo "===BEGIN $name.node"; cat /tmp/$name.node; echo "===END"
}
# classic and FD, the sender takes the interface down before frame 15 and up before frame 25
run classic vcan0 --frames 40 --objects 10 --period-ms 5 --down-at 15 --up-at 25
ip link set vcan1 up
run fd vcan1 --fd --frames 40 --objects 10 --period-ms 5 --down-at 15 --up-at 25
# `ip link set vcan0 down` from outside while the sender runs
ip link set vcan0 up
candump -D -L vcan0 > /tmp/ext.dump & cd=$!
sleep 0.3
/bin/can_vm_node vcan0 --frames 60 --objects 4 --period-ms 20 > /tmp/ext.node & nd=$!
sleep 0.4; ip link set vcan0 down; echo "VM ext down"; sleep 0.4; ip link set vcan0 up; echo "VM ext up"
wait $nd; echo "VM ext node exit $?"
sleep 0.3; kill -INT $cd; wait $cd
echo "===BEGIN ext.dump"; cat /tmp/ext.dump; echo "===END"
echo "===BEGIN ext.node"; cat /tmp/ext.node; echo "===END"
# opening errors: CAN FD frames on a classic-MTU interface, an interface that does not exist
/bin/can_vm_node vcan0 --fd --frames 1; echo "VM fd-on-classic exit $?"
/bin/can_vm_node nosuch0 --frames 1; echo "VM missing-iface exit $?"
echo "VM done"
sync; poweroff -f
EOF
chmod +x "$ird/init"
( cd "$ird" && find . | busybox cpio -o -H newc 2>/dev/null | gzip -1 > "$cache/initrd.gz" )

out="$cache/run"
rm -rf "$out"; mkdir -p "$out"
t0=$(date +%s.%N)
timeout 120 qemu-system-x86_64 -accel tcg -m 384 -nographic -nic none -no-reboot \
  -kernel "$vmlinuz" -initrd "$cache/initrd.gz" \
  -append "console=ttyS0 quiet panic=-1 rdinit=/init" > "$out/console.log" 2>&1 || true
t1=$(date +%s.%N)
awk -v a="$t0" -v b="$t1" 'BEGIN{printf "VM run %.1f s (boot + 3 runs)\n", b - a}'
grep -a '^VM ' "$out/console.log" | tr -d '\r' || true
# split the sections
tr -d '\r' < "$out/console.log" | awk -v d="$out" '
  /^===BEGIN /{f=d "/" $2; printf "" > f; next} /^===END/{f=""; next} f!=""{print >> f}'
grep -aq '^VM done' "$out/console.log" || { echo "FAIL: the VM did not finish (see $out/console.log)"; exit 1; }
exec "$py" "$here/check_dump.py" "$out" "$root_dir/lib/io_can"
