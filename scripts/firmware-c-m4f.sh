#!/usr/bin/env bash
# The exported C controller on a Cortex-M4F: `ftofc-design export-c specs/example1.toml
# --float f32` built with arm-none-eabi-gcc into examples/c-cortex-m4f (closed loop with the
# spec's plant, 100000 samples), run under QEMU (mps2-an386: Cortex-M4 with FPU,
# semihosting) and compared with the Rust firmware's host run of the same loop
# (examples/cortex-m4f, `generated` lines). Prints scripts/firmware-m4f.sh's three lines (the
# Rust firmware), then three of its own:
#   bit-identical to Rust: yes|no          every line of the C firmware's output vs the Rust
#   step instructions: G (Rust: R)         Thumb-2 instructions executed per step call
#   flash: N bytes (.text), ram: M bytes   of the C firmware (.data + .bss)
# Everything else goes to stderr. Exit 1 if the outputs differ (or a run fails), 2 if a tool
# is missing and cannot be installed.
#
# Instruction counts, the same way for both: QEMU translating one instruction per block
# (-one-insn-per-tb / -singlestep) logs every executed block in the step function and its
# callees; G = instructions logged / calls (100000, transient and steady state, prologue and
# epilogue included). R is scripts/firmware-m4f.sh's count of the Rust `generated_step`.
#
# Usage: scripts/firmware-c-m4f.sh     (installs what is missing; idempotent)
#        FTOFC_DESIGN=path/to/ftofc-design scripts/firmware-c-m4f.sh   (skip its release build)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
log() { echo "$@" >&2; }

# --- what is missing, installed idempotently ---------------------------------------------
SUDO=
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
apt_pkgs=()
command -v arm-none-eabi-gcc >/dev/null || apt_pkgs+=(gcc-arm-none-eabi)
command -v qemu-system-arm >/dev/null || apt_pkgs+=(qemu-system-arm)
if [ ${#apt_pkgs[@]} -gt 0 ]; then
  log "installing ${apt_pkgs[*]}"
  $SUDO apt-get update -qq >&2
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
    "${apt_pkgs[@]}" >&2 || { log "cannot install ${apt_pkgs[*]}"; exit 2; }
fi

WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

# --- the Rust reference: its firmware count and its host run of the same loop -------------
log "running scripts/firmware-m4f.sh (the Rust firmware: reference output and count)"
rust_lines=$(scripts/firmware-m4f.sh)
# The Rust firmware's own three lines first, so one run of this script reports both.
printf '%s\n' "$rust_lines"
R=$(sed -n 's/^step instructions: \([0-9.]*\) .*/\1/p' <<<"$rust_lines")
[ -n "$R" ] || { log "no Rust step count from scripts/firmware-m4f.sh"; exit 1; }
HOST=$(rustc -vV | sed -n 's/^host: //p')
examples/cortex-m4f/target/"$HOST"/release/ftofc-m4f | grep -v '^hand ' >"$WORK/rust.txt"

# --- export and build ------------------------------------------------------------------------
log "exporting specs/example1.toml as C (f32, prefix ctl)"
# FTOFC_DESIGN: an ftofc-design binary already built (default: build the release one).
BIN=${FTOFC_DESIGN:-}
if [ -z "$BIN" ]; then
  cargo build --release --locked -q -p ftofc-design >&2
  BIN="${CARGO_TARGET_DIR:-target}/release/ftofc-design"
fi
"$BIN" export-c specs/example1.toml \
  --prefix ctl --float f32 --out "$WORK/gen" >&2
SRC=examples/c-cortex-m4f
ARCH=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
# The flags the exported header names (-ffp-contract=off: no fused multiply-add), strict.
CFLAGS=(-std=c99 -O2 -ffp-contract=off -Wall -Wextra -Werror -g)
STRICT=(-pedantic -Wconversion -Wdouble-promotion)
cc() { arm-none-eabi-gcc "${ARCH[@]}" "${CFLAGS[@]}" "$@"; }
cc "${STRICT[@]}" -c "$WORK/gen/ctl.c" -I "$WORK/gen" -o "$WORK/ctl.o"
cc "${STRICT[@]}" -c "$SRC/plant.c" -o "$WORK/plant.o"
cc -c "$SRC/main.c" -I "$WORK/gen" -I "$SRC" -o "$WORK/main.o"
cc -c "$SRC/io.c" -o "$WORK/io.o"
cc -c "$SRC/startup.c" -o "$WORK/startup.o"
ELF=$WORK/ftofc-c-m4f.elf
cc -nostdlib -T "$SRC/link.ld" "$WORK"/{startup,main,plant,io,ctl}.o -lgcc -o "$ELF"
undefined=$(arm-none-eabi-nm -u "$WORK/ctl.o" | awk '{ print $2 }' | tr '\n' ' ')
log "ctl.o needs: ${undefined:-nothing} (libgcc's soft double for the measured-period path)"
if grep -qwE 'malloc|free|calloc|realloc|exp|expf|expm1|expm1f|ceil|floor|sin|cos|pow' <<<"$undefined"; then
  log "ctl.o needs the heap or libm"; exit 1
fi

# --- run and compare -------------------------------------------------------------------------
QEMU=(qemu-system-arm -cpu cortex-m4 -machine mps2-an386 -nographic
  -semihosting-config enable=on,target=native -kernel "$ELF")
qemu_rc=0
timeout 300 "${QEMU[@]}" >"$WORK/c.txt" || qemu_rc=$?
identical=no
if [ "$qemu_rc" -eq 0 ] && [ -s "$WORK/rust.txt" ] && cmp -s "$WORK/c.txt" "$WORK/rust.txt"; then
  identical=yes
else
  log "QEMU exit code $qemu_rc; first differences (< C, > Rust):"
  diff "$WORK/c.txt" "$WORK/rust.txt" | head -5 >&2 || true
fi
log "compared $(wc -l <"$WORK/rust.txt") lines (trajectory every 1000 samples, FNV-1a of every sample)"

# --- instructions per step -------------------------------------------------------------------
arm-none-eabi-nm -S --defined-only "$ELF" | awk 'NF == 4 { print $1, $2, $4 }' >"$WORK/syms"
disasm() { arm-none-eabi-objdump -d --no-show-raw-insn "$ELF" |
  awk -v f="<$1>:" '$2 == f { on = 1; next } on && /^$/ { exit } on'; }
# The function and every function it calls, transitively.
closure() {
  local todo=("$1") seen=" " f
  while [ ${#todo[@]} -gt 0 ]; do
    f=${todo[0]}; todo=("${todo[@]:1}")
    case "$seen" in *" $f "*) continue ;; esac
    seen="$seen$f "
    echo "$f"
    while read -r callee; do todo+=("$callee"); done < <(disasm "$f" |
      sed -nE 's/.*\t(bl|blx|b|b\.w)\t[0-9a-f]+ <([^+>]+)>.*/\2/p' | sort -u | grep -vx "$f" || true)
  done
}
closure ctl_step | sort -u >"$WORK/counted"
ranges=$(awk 'NR == FNR { want[$1] = 1; next } ($3 in want) { printf "%s0x%s+0x%s", sep, $1, $2; sep = "," }' \
  "$WORK/counted" "$WORK/syms")
log "counting executed instructions in: $(tr '\n' ' ' <"$WORK/counted")"
if qemu-system-arm -help | grep -q -- '-one-insn-per-tb'; then ONE=(-one-insn-per-tb); else ONE=(-singlestep); fi
step_addr=$(awk '$3 == "ctl_step" { print $1 }' "$WORK/syms" | sed 's/^0*//')
read -r n calls < <(timeout 900 "${QEMU[@]}" "${ONE[@]}" -d exec,nochain -dfilter "$ranges" \
  -D /proc/self/fd/3 3>&1 >/dev/null 2>/dev/null |
  awk -v a="$step_addr" '{ split($4, f, "/"); pc = f[2]; sub(/^0+/, "", pc); n++; if (pc == a) calls++ }
    END { print n + 0, calls + 0 }')
[ "$calls" -gt 0 ] || { log "no step was traced"; exit 1; }
G=$(awk -v n="$n" -v c="$calls" 'BEGIN { printf "%.1f", n / c }')
log "executed: $n instructions in $calls calls of ctl_step"
log "static: ctl_step has $(disasm ctl_step | grep -cE '^ +[0-9a-f]+:') instructions; ctl.o .text $(arm-none-eabi-size -A "$WORK/ctl.o" | awk '$1 == ".text" { print $2 }') bytes"

# --- sizes -------------------------------------------------------------------------------------
section() { arm-none-eabi-size -A "$ELF" | awk -v s="$1" '$1 == s { print $2; f = 1 } END { if (!f) print 0 }'; }
text=$(section .text)
ram=$(($(section .data) + $(section .bss)))
log "flash image: .vectors $(section .vectors) + .text $text + .rodata $(section .rodata) + .data $(section .data) bytes"

echo "bit-identical to Rust: $identical"
echo "step instructions: $G (Rust: $R)"
echo "flash: $text bytes (.text), ram: $ram bytes"
[ "$identical" = yes ]
