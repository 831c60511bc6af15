#!/usr/bin/env bash
# Runs vsgrasp's raw-socket CAN tests against a real kernel CAN stack: boots the generic
# Debian kernel under qemu (software emulation), loads the CAN modules, creates vcan0, runs
# the given test executables (and optionally a driver and a hand emulator as two processes),
# and returns their status. See shared/reference/vcan-under-qemu.md.
#
# Usage: scripts/qemu-can-test.sh [--cache DIR] [--timeout S] [--kvm | --host-clock]
#            [--env NAME=VALUE ...] --test EXE [--test EXE ...]
#            [--two-process DRIVER EMULATOR] [--cli VSGRASP PLAN.json]
#
# --cli also runs the `vsgrasp` command itself on vcan0: `vsgrasp emulate --scripted` and
# `vsgrasp execute --dry-run --plan PLAN.json` (an allegro-v4 plan, e.g. the
# built-in datasets/plans/allegro-v4/glue-stick/2-finger-top.json) as two processes for 2.5 s with --record, then `vsgrasp canlog` on
# the recorded session; it fails on any non-zero exit or a missed cycle. Then it runs
# `execute --dry-run --reconnect` and takes vcan0 down and up mid-run: the run must stop naming
# vcan0, reconnect, re-run the lifecycle (the firmware version read again) and exit 0; and,
# where can-utils' cansend is installed, `execute --max-unknown-frames-per-s 10` while 20
# unknown frames are sent: it must stop (exit 4) naming vcan0, the frame and the rule.
#
# Guest time: by default the guest runs on qemu's instruction-counting clock (-icount
# shift=0,sleep=off: 1 ns per instruction, idle time skipped; one vCPU), so a loaded host
# cannot stall guest time and the 333 Hz two-process test measures the guest's code path, not
# the host's scheduler (on a host with load 10 on 2 cores, host-clock runs saw 30 ms stalls).
# It boots slower (≈ 1.5e9 instructions). --host-clock uses the host clock (multi-threaded
# TCG, -smp 2) instead; --kvm (opt-in: nested "kvm-pvm" hosts hang a stock kernel) implies it.
#
# Exit status: 0 all passed; 1 a test failed, or no exit marker (hang, kernel panic) or the
# image could not be built; 77 skipped, only when qemu-system-x86_64 is missing or no kernel
# package can be had (the reason is printed).
set -euo pipefail

cache="${VSG_QEMU_CACHE:-${TMPDIR:-/tmp}/vsgrasp-qemu-can}"
timeout_s=300
accel="tcg"
clock_args=(-icount shift=0,sleep=off)
smp=1  # icount runs one vCPU thread; -smp 2 with it does not boot in reasonable time
tests=()
envs=()
driver=""
emulator=""
cli=""
cli_plan=""

die() { echo "qemu-can-test: $*" >&2; exit 1; }
skip() { echo "qemu-can-test: SKIPPED: $*" >&2; exit 77; }

while (($#)); do
  case "$1" in
    --cache) cache="$2"; shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --kvm) accel="kvm"; clock_args=(); smp=2; shift ;;
    --host-clock) clock_args=(); smp=2; shift ;;
    --test) tests+=("$2"); shift 2 ;;
    --env) envs+=("$2"); shift 2 ;;  # exported in the guest, e.g. GTEST_FILTER=...
    --two-process) driver="$2"; emulator="$3"; shift 3 ;;
    --cli) cli="$2"; cli_plan="$3"; shift 3 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
((${#tests[@]})) || [[ -n "$driver" ]] || [[ -n "$cli" ]] ||
  die "nothing to run: give --test EXE, --two-process or --cli"
[[ -z "$cli" || -f "$cli_plan" ]] || die "--cli: plan '$cli_plan' missing"
for exe in "${tests[@]}" $driver $emulator $cli; do
  [[ -x "$exe" ]] || die "test executable '$exe' missing or not executable (build it first)"
done

command -v qemu-system-x86_64 >/dev/null ||
  skip "qemu-system-x86_64 not installed (scripts/install-deps.sh --test installs qemu-system-x86)"
busybox="$(command -v busybox || true)"
[[ -n "$busybox" ]] || die "busybox missing (scripts/install-deps.sh --test installs busybox-static)"
if ldd "$busybox" >/dev/null 2>&1; then
  die "$busybox is dynamically linked; the initramfs needs busybox-static"
fi
command -v cpio >/dev/null || die "cpio missing (scripts/install-deps.sh --test)"
mkdir -p "$cache"

# --- the kernel: the generic package linux-image-amd64 depends on (never -cloud: no CAN) ---
modules=(kernel/net/can/can.ko kernel/drivers/net/can/dev/can-dev.ko
         kernel/drivers/net/can/vcan.ko kernel/net/can/can-raw.ko)
kernel_ready() {  # $1 = folder holding vmlinuz and the four modules
  [[ -f "$1/vmlinuz" ]] || return 1
  local m
  for m in "${modules[@]}"; do [[ -f "$1/$(basename "$m")" ]] || return 1; done
}
pkg="$(apt-cache depends linux-image-amd64 2>/dev/null |
       awk '/Depends: linux-image-[0-9].*-amd64$/ {print $2; exit}' || true)"
kdir=""
if [[ -n "$pkg" ]]; then
  kdir="$cache/$pkg"
  if ! kernel_ready "$kdir"; then
    echo "qemu-can-test: fetching $pkg (apt-get download)"
    dl="$cache/download"
    rm -rf "$dl"; mkdir -p "$dl"
    if (cd "$dl" && apt-get download -qq "$pkg" >/dev/null 2>&1); then
      deb="$(ls "$dl"/*.deb | head -1)"
      ex="$dl/extract"; mkdir -p "$ex"
      dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$ex" --wildcards \
        './boot/vmlinuz-*' './lib/modules/*/kernel/net/can/*' \
        './lib/modules/*/kernel/drivers/net/can/*' 2>/dev/null ||
        dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$ex"
      mkdir -p "$kdir"
      cp "$ex"/boot/vmlinuz-* "$kdir/vmlinuz"
      for m in "${modules[@]}"; do
        src="$(ls -d "$ex"/lib/modules/*/"$m"* 2>/dev/null | head -1 || true)"
        [[ -n "$src" ]] || die "$pkg has no $m (is it the generic kernel?)"
        case "$src" in
          *.xz) xz -dc "$src" > "$kdir/$(basename "$m")" ;;
          *.zst) zstd -dqc "$src" > "$kdir/$(basename "$m")" ;;
          *) cp "$src" "$kdir/$(basename "$m")" ;;
        esac
      done
      rm -rf "$dl"
    else
      rm -rf "$dl"
      echo "qemu-can-test: apt-get download $pkg failed" >&2
      kdir=""
    fi
  fi
fi
if [[ -z "$kdir" ]] || ! kernel_ready "$kdir"; then
  # Offline: fall back to any kernel fetched before.
  kdir=""
  for d in "$cache"/linux-image-*-amd64; do
    if kernel_ready "$d"; then kdir="$d"; fi
  done
  [[ -n "$kdir" ]] || skip "no kernel package: apt-cache depends linux-image-amd64 gave" \
    "'${pkg:-nothing}' and apt-get download failed, with nothing cached in $cache"
  echo "qemu-can-test: using cached $(basename "$kdir")"
fi

# --- the initramfs: busybox, modules, test binaries and their shared libraries ---
work="$(mktemp -d "$cache/run.XXXXXX")"
trap 'rm -rf "$work"' EXIT
root="$work/root"
mkdir -p "$root"/{bin,dev,proc,sys,tmp,modules,etc}
cp "$busybox" "$root/bin/busybox"
for m in "${modules[@]}"; do cp "$kdir/$(basename "$m")" "$root/modules/"; done

# Shared libraries go to one folder of the image, /vsglib, found through LD_LIBRARY_PATH
# (searched before a binary's RUNPATH), not to the paths they have on the host: a build tree
# under /tmp, /dev, /proc or /sys would be hidden by what the guest mounts there. Only the
# dynamic loader keeps its host path (PT_INTERP names it; it lives in /lib64 or /lib).
libdir=/vsglib
mkdir -p "$root$libdir"
copy_with_libs() {  # $1 = executable; copies it to /bin and its libraries to $libdir
  cp -L "$1" "$root/bin/$(basename "$1")"
  local kind lib dest
  # ldd lists libraries as "name => /path (addr)" and the dynamic loader as "/path (addr)".
  while read -r kind lib; do
    [[ -n "$lib" && -f "$lib" ]] || continue
    if [[ "$kind" == loader ]]; then
      dest="$root$lib"
      mkdir -p "$(dirname "$dest")"
    else
      dest="$root$libdir/$(basename "$lib")"
      if [[ -f "$dest" ]] && ! cmp -s "$lib" "$dest"; then
        die "two different libraries named $(basename "$lib") (one is $lib): cannot share $libdir"
      fi
    fi
    [[ -f "$dest" ]] || cp -L "$lib" "$dest"
  done < <(ldd "$1" 2>/dev/null |
           awk '/=> \//{print "lib", $3} /^[ \t]*\/[^ ]+ \(/{print "loader", $1}')
}
names=()
for exe in "${tests[@]}"; do copy_with_libs "$exe"; names+=("$(basename "$exe")"); done
[[ -n "$driver" ]] && copy_with_libs "$driver" && copy_with_libs "$emulator"
if [[ -n "$cli" ]]; then
  copy_with_libs "$cli"
  cp "$cli_plan" "$root/etc/vsg-allegro-plan.json"
fi
canplayer_note="canplayer not in the image: the replay test reads the log with the project's own reader"
if command -v canplayer >/dev/null; then
  copy_with_libs "$(command -v canplayer)"
  canplayer_note="canplayer in the image"
fi
echo "qemu-can-test: $canplayer_note"
command -v cansend >/dev/null && copy_with_libs "$(command -v cansend)"

{
  echo '#!/bin/busybox sh'
  echo '/bin/busybox --install -s /bin'
  echo 'export PATH=/bin'
  echo 'mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev'
  echo 'mount -t tmpfs tmp /tmp'
  echo 'for m in can can-dev vcan can-raw; do insmod /modules/$m.ko || echo "VSG-INSMOD-FAILED $m"; done'
  echo 'ip link add dev vcan0 type vcan && ip link set dev vcan0 up || echo "VSG-VCAN-FAILED"'
  echo "export LD_LIBRARY_PATH=$libdir"
  echo 'export VSG_REQUIRE_SOCKETCAN=1 VSG_VCAN=vcan0 HOME=/tmp TMPDIR=/tmp'
  [[ -x "$root/bin/canplayer" ]] && echo 'export VSG_CANPLAYER=/bin/canplayer'
  for e in "${envs[@]}"; do printf "export '%s'\n" "$e"; done
  echo 'status=0'
  for n in "${names[@]}"; do
    echo "echo '=== VSG-RUN $n'"
    echo "/bin/$n --gtest_color=no; rc=\$?"
    echo "echo \"=== VSG-RC $n \$rc\"; [ \$rc -eq 0 ] || status=1"
  done
  if [[ -n "$driver" ]]; then
    d="$(basename "$driver")"; e="$(basename "$emulator")"
    echo "echo '=== VSG-RUN two-process $d + $e'"
    echo "/bin/$e --interface vcan0 --duration 6 & epid=\$!"
    echo "sleep 1"
    echo "/bin/$d --interface vcan0 --duration 2.5; rc=\$?"
    echo "wait \$epid; erc=\$?"
    echo "echo \"=== VSG-RC two-process \$rc emulator \$erc\"; [ \$rc -eq 0 ] && [ \$erc -eq 0 ] || status=1"
  fi
  if [[ -n "$cli" ]]; then
    c="/bin/$(basename "$cli")"
    echo "echo '=== VSG-RUN cli: vsgrasp execute --dry-run against vsgrasp emulate --scripted'"
    echo "$c emulate --hand allegro-v4 --can vcan0 --scripted --duration-s 6 & epid=\$!"
    echo "sleep 1"
    echo "$c execute --plan /etc/vsg-allegro-plan.json --hand allegro-v4 --can vcan0 --dry-run --duration-s 2.5 --record /tmp/vsg_cli.log >/tmp/vsg_cli.out 2>&1; rc=\$?"
    echo "cat /tmp/vsg_cli.out"
    echo "grep -q 'missed 0;' /tmp/vsg_cli.out || { echo 'cli: missed cycles'; rc=1; }"
    echo "wait \$epid; erc=\$?"
    echo "$c canlog /tmp/vsg_cli.log; lrc=\$?"
    echo "echo \"=== VSG-RC cli execute \$rc emulate \$erc canlog \$lrc\"; [ \$rc -eq 0 ] && [ \$erc -eq 0 ] && [ \$lrc -eq 0 ] || status=1"
    # Robustness: vcan0 taken down and up while execute runs with --reconnect: the driver must
    # stop the hand naming vcan0, reconnect and re-run the lifecycle, and finish the duration.
    echo "echo '=== VSG-RUN cli: execute --reconnect with vcan0 taken down and up mid-run'"
    echo "$c emulate --hand allegro-v4 --can vcan0 --scripted --duration-s 9 & epid=\$!"
    echo "sleep 1"
    echo "$c execute --plan /etc/vsg-allegro-plan.json --hand allegro-v4 --can vcan0 --dry-run --reconnect --reconnect-timeout-s 5 --duration-s 4 >/tmp/vsg_rc.out 2>&1 & xpid=\$!"
    echo "sleep 1.5; ip link set dev vcan0 down; sleep 1; ip link set dev vcan0 up"
    echo "wait \$xpid; rc=\$?"
    echo "cat /tmp/vsg_rc.out"
    echo "grep -q 'reconnect 1 of 3 after: .*vcan0: ' /tmp/vsg_rc.out || { echo 'reconnect: no stop naming vcan0, or no reconnect'; rc=1; }"
    echo "[ \$(grep -c '^activate: active' /tmp/vsg_rc.out) -ge 2 ] || { echo 'reconnect: the lifecycle did not run again'; rc=1; }"
    echo "[ \$(grep -c 'firmware 256' /tmp/vsg_rc.out) -ge 2 ] || { echo 'reconnect: firmware version not read again'; rc=1; }"
    echo "wait \$epid; erc=\$?"
    echo "echo \"=== VSG-RC cli reconnect \$rc emulate \$erc\"; [ \$rc -eq 0 ] && [ \$erc -eq 0 ] || status=1"
    # Unknown frames on the wire (another node the host does not know, sent with cansend):
    # with --max-unknown-frames-per-s 10 the run must stop naming vcan0, the frame and the rule.
    if [[ -x "$root/bin/cansend" ]]; then
      echo "echo '=== VSG-RUN cli: execute --max-unknown-frames-per-s 10 against unknown frames'"
      echo "$c emulate --hand allegro-v4 --can vcan0 --scripted --duration-s 6 & epid=\$!"
      echo "sleep 1"
      echo "$c execute --plan /etc/vsg-allegro-plan.json --hand allegro-v4 --can vcan0 --dry-run --max-unknown-frames-per-s 10 --duration-s 3 >/tmp/vsg_uk.out 2>&1 & xpid=\$!"
      echo "sleep 1.5; i=0; while [ \$i -lt 20 ]; do cansend vcan0 7F0#0102; i=\$((i+1)); done"
      echo "wait \$xpid; rc=\$?"
      echo "cat /tmp/vsg_uk.out"
      echo "[ \$rc -eq 4 ] || { echo \"unknown frames: exit \$rc, not 4\"; rc=1; }"
      echo "grep -q 'vcan0: unknown frame 7F0#0102 (identifier of no Allegro V4 message): 11 unknown frames within 1 s exceed max_unknown_frames_per_s = 10' /tmp/vsg_uk.out && rc=0 || { echo 'unknown frames: no stop naming the frame and the rule'; rc=1; }"
      echo "wait \$epid; erc=\$?"
      echo "echo \"=== VSG-RC cli unknown-frames \$rc emulate \$erc\"; [ \$rc -eq 0 ] && [ \$erc -eq 0 ] || status=1"
    else
      echo "echo '=== VSG-NOTE cansend not in the image: the unknown-frame run is left out'"
    fi
  fi
  echo 'echo "VSG-QEMU-EXIT $status"'
  echo 'poweroff -f'
} > "$root/init"
chmod +x "$root/init"
(cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) > "$work/initrd.gz"
echo "qemu-can-test: initramfs $(du -h "$work/initrd.gz" | cut -f1), kernel $(basename "$kdir")"

# --- boot and collect the serial console ---
log="$cache/serial.log"
start=$(date +%s.%N)
set +e
timeout "$timeout_s" qemu-system-x86_64 -machine "accel=$accel" "${clock_args[@]}" -m 512M -smp "$smp" \
  -nographic \
  -no-reboot -nic none -kernel "$kdir/vmlinuz" -initrd "$work/initrd.gz" \
  -append 'console=ttyS0 quiet loglevel=3 panic=-1' </dev/null >"$log" 2>&1
qrc=$?
set -e
end=$(date +%s.%N)
tr -d '\r' <"$log" | sed -e 's/\x1b\[[0-9;?]*[a-zA-Z]//g' -e 's/\x1bc//g' >"$log.txt"
sed -n '/=== VSG-RUN/,$p' "$log.txt"
wall=$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.1f", b - a}')
echo "qemu-can-test: boot + tests took ${wall} s wall time (accel=$accel ${clock_args[*]:-host clock}, qemu status $qrc)"
echo "qemu-can-test: $canplayer_note"
grep -q 'VSG-INSMOD-FAILED' "$log.txt" && die "a CAN module failed to load (see $log.txt)"
grep -q 'VSG-VCAN-FAILED' "$log.txt" && die "creating vcan0 failed (see $log.txt)"
marker="$(grep -a -o 'VSG-QEMU-EXIT [0-9]*' "$log.txt" | tail -1 || true)"
if [[ -z "$marker" ]]; then
  ((qrc == 124)) && die "no exit marker: qemu timed out after ${timeout_s} s (see $log.txt)"
  die "no exit marker: the guest stopped early, e.g. a kernel panic (see $log.txt)"
fi
exit "${marker##* }"
