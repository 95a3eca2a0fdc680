#!/usr/bin/env bash
# The generated f32 controller on a Cortex-M4F: builds examples/cortex-m4f
# (release, thumbv7em-none-eabihf), runs it under QEMU (mps2-an386: Cortex-M4 with FPU,
# semihosting), runs the same library code on the host, and prints exactly three lines:
#   bit-identical: yes|no                       every line of the QEMU output vs the host's
#   step instructions: G (hand-written f32: H)  Thumb-2 instructions executed per `step`
#   flash: N bytes (.text), ram: M bytes (.data + .bss)
# Everything else (builds, details) goes to stderr. Exit 1 if the outputs differ (or a run
# fails), 2 if a tool is missing and cannot be installed.
#
# Instruction count (the same way for both): QEMU runs the firmware once more translating one
# instruction per block (-singlestep / -one-insn-per-tb) and logs every executed block whose
# address lies in the `#[inline(never)]` wrapper `ftofc_m4f::generated_step` or
# `ftofc_m4f::hand_step` or in a function either calls (found with llvm-objdump: the
# hand-written reference's f32 max/min are the libcalls fmaxf/fminf on ARMv7E-M). G and H are
# the instructions logged, callees included, divided by the number of calls (100000 each, the
# whole run: transient and steady state), prologue and epilogue included. The static size of
# each function's body (every instruction in it, each path counted once) goes to stderr.
#
# Usage: scripts/firmware-m4f.sh        (installs what is missing; idempotent)
set -euo pipefail
cd "$(dirname "$0")/../examples/cortex-m4f"
# shellcheck source=scripts/lib/target-dir.sh
. ../../scripts/lib/target-dir.sh
log() { echo "$@" >&2; }

# --- what is missing, installed idempotently ---------------------------------------------
SUDO=
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
apt_pkgs=()
command -v qemu-system-arm >/dev/null || apt_pkgs+=(qemu-system-arm)
for t in llvm-objdump llvm-nm llvm-size; do
  command -v "$t" >/dev/null || { apt_pkgs+=(llvm); break; }
done
if [ ${#apt_pkgs[@]} -gt 0 ]; then
  log "installing ${apt_pkgs[*]}"
  $SUDO apt-get update -qq >&2
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
    "${apt_pkgs[@]}" >&2 || { log "cannot install ${apt_pkgs[*]}"; exit 2; }
fi
rustup target list --installed | grep -qx thumbv7em-none-eabihf ||
  rustup target add thumbv7em-none-eabihf >&2 || { log "cannot add the target"; exit 2; }

# --- builds (the compile-time design runs on the host once, shared by both targets) ------
HOST=$(rustc -vV | sed -n 's/^host: //p')
log "building the firmware (thumbv7em-none-eabihf) and the host binary ($HOST)"
cargo build --release --locked >&2
cargo build --release --locked --target "$HOST" >&2
# Wherever cargo put them (CARGO_TARGET_DIR, a config's target-dir, or ./target).
TARGET_DIR=$(cargo_target_dir) || exit 2
ELF=$TARGET_DIR/thumbv7em-none-eabihf/release/ftofc-m4f
HOSTBIN=$TARGET_DIR/$HOST/release/ftofc-m4f
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

QEMU=(qemu-system-arm -cpu cortex-m4 -machine mps2-an386 -nographic
  -semihosting-config enable=on,target=native -kernel "$ELF")

# --- the two runs --------------------------------------------------------------------------
qemu_rc=0
timeout 300 "${QEMU[@]}" >"$WORK/qemu.txt" || qemu_rc=$?
"$HOSTBIN" >"$WORK/host.txt"
lines=$(wc -l <"$WORK/host.txt")
identical=no
if [ "$qemu_rc" -eq 0 ] && [ "$lines" -gt 0 ] && cmp -s "$WORK/qemu.txt" "$WORK/host.txt"; then
  identical=yes
else
  log "QEMU exit code $qemu_rc; first differences (< QEMU, > host):"
  diff "$WORK/qemu.txt" "$WORK/host.txt" | head -5 >&2 || true
fi
log "compared $lines lines (the trajectories every 1000 samples and an FNV-1a hash of every sample)"

# --- instructions per step -----------------------------------------------------------------
# "ADDR SIZE NAME" of every defined function (mangled names: QEMU's trace prints those).
llvm-nm -S --defined-only "$ELF" | awk 'NF == 4 { print $1, $2, $4 }' >"$WORK/syms"
symbol() { awk -v re="$1" '$3 ~ re { print $3; exit }' "$WORK/syms"; }
GEN=$(symbol 'ftofc_m4f[0-9]+generated_step')
HAND=$(symbol 'ftofc_m4f[0-9]+hand_step')
[ -n "$GEN" ] && [ -n "$HAND" ] || { log "step wrappers not found in $ELF"; exit 2; }
disasm() { llvm-objdump -d --no-show-raw-insn --disassemble-symbols="$1" "$ELF"; }
# Instruction lines of one function (its literal pool is not disassembled as code).
static_count() { disasm "$1" | grep -cE '^ +[0-9a-f]+:[[:space:]]+[a-z]'; }
# The function and every function it calls, transitively.
closure() {
  local todo=("$1") seen=" " f
  while [ ${#todo[@]} -gt 0 ]; do
    f=${todo[0]}; todo=("${todo[@]:1}")
    case "$seen" in *" $f "*) continue ;; esac
    seen="$seen$f "
    echo "$f"
    while read -r addr; do
      f=$(awk -v a="$addr" '$1 == a { print $3; exit }' "$WORK/syms")
      if [ -n "$f" ]; then todo+=("$f"); fi
    done < <(disasm "$f" | sed -nE 's/.*\t(bl|blx|b|b\.w)\t(0x[0-9a-f]+) <[^+>]*>.*/\2/p' |
      xargs -r printf '%08x\n' | sort -u)
  done
}
{ closure "$GEN"; closure "$HAND"; } | sort -u >"$WORK/counted"
ranges=$(awk 'NR == FNR { want[$1] = 1; next } ($3 in want) { printf "%s0x%s+0x%s", sep, $1, $2; sep = "," }' \
  "$WORK/counted" "$WORK/syms")
log "counting executed instructions in: $(tr '\n' ' ' <"$WORK/counted")"
qemu_help=$(qemu-system-arm -help)
if grep -q -- '-one-insn-per-tb' <<<"$qemu_help"; then ONE=(-one-insn-per-tb); else ONE=(-singlestep); fi
gen_addr=$(awk -v s="$GEN" '$3 == s { print $1 }' "$WORK/syms")
hand_addr=$(awk -v s="$HAND" '$3 == s { print $1 }' "$WORK/syms")
# Trace lines: "Trace 0: HOSTPTR [CSBASE/PC/FLAGS/CFLAGS] SYMBOL". Callee instructions count
# for the wrapper entered last; a call is an execution of the wrapper's first instruction.
counts=$(timeout 900 "${QEMU[@]}" "${ONE[@]}" -d exec,nochain -dfilter "$ranges" \
  -D /proc/self/fd/3 3>&1 >/dev/null 2>/dev/null |
  awk -v g="$GEN" -v h="$HAND" -v ga="$gen_addr" -v ha="$hand_addr" '
    function close_call(w) { if (len[w] > 0) { if (!(w in lo) || len[w] < lo[w]) lo[w] = len[w]; if (len[w] > hi[w]) hi[w] = len[w] }; len[w] = 0 }
    BEGIN { sub(/^0+/, "", ga); sub(/^0+/, "", ha) }
    { split($4, f, "/"); pc = f[2]; sub(/^0+/, "", pc) }
    $NF == g { cur = "g"; if (pc == ga) { close_call(cur); calls[cur]++ } }
    $NF == h { cur = "h"; if (pc == ha) { close_call(cur); calls[cur]++ } }
    cur != "" { n[cur]++; len[cur]++; per[$NF]++ }
    END { close_call("g"); close_call("h")
          for (s in per) printf "  %d instructions in %s\n", per[s], s > "/dev/stderr"
          printf "%d %d %d %d %d %d %d %d\n", n["g"], calls["g"], lo["g"], hi["g"], n["h"], calls["h"], lo["h"], hi["h"] }')
read -r gen_n gen_calls gen_lo gen_hi hand_n hand_calls hand_lo hand_hi <<<"$counts"
[ "$gen_calls" -gt 0 ] && [ "$hand_calls" -gt 0 ] || { log "no step was traced"; exit 1; }
per_call() { awk -v n="$1" -v c="$2" 'BEGIN { printf "%.1f", n / c }'; }
G=$(per_call "$gen_n" "$gen_calls")
H=$(per_call "$hand_n" "$hand_calls")
log "executed: generated $gen_n instructions in $gen_calls calls ($gen_lo..$gen_hi per call), hand-written $hand_n in $hand_calls calls ($hand_lo..$hand_hi per call)"
log "static (instructions in the function body): generated $(static_count "$GEN"), hand-written $(static_count "$HAND") (+ its callees)"

# --- sizes from the section headers ----------------------------------------------------------
section() { llvm-size -A "$ELF" | awk -v s="$1" '$1 == s { print $2; f = 1 } END { if (!f) print 0 }'; }
text=$(section .text)
ram=$(($(section .data) + $(section .bss)))
log "flash image: .vector_table $(section .vector_table) + .text $text + .rodata $(section .rodata) + .data $(section .data) bytes"

echo "bit-identical: $identical"
echo "step instructions: $G (hand-written f32: $H)"
echo "flash: $text bytes (.text), ram: $ram bytes (.data + .bss)"
[ "$identical" = yes ]
