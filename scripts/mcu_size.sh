#!/usr/bin/env bash
# Flash cost of the estimator on a Cortex-M4F: builds mechanoreception-mcu for
# thumbv7em-none-eabihf in release, links the static library with rust-lld
# --gc-sections keeping only the named C entry points, and prints the .text
# bytes of
#   - mech_estimator_f32_step itself and the Rust Estimator::step it calls,
#   - everything the f32 step pulls in (estimator, libm, soft-float helpers),
#   - what a firmware links: mech_params_default + mech_estimator_f32_init + step,
#   - the same two links for the f64 API, for comparison (double is software
#     floating point on this core).
# A firmware's own linker script, startup code and vector table are not
# counted; .rodata (tables, constants) is printed beside .text.
#
# Needs: rustup (the target and rust-lld come with it) and llvm-size/llvm-nm.
# They are taken, in this order, from rustup's llvm-tools component of the
# active toolchain, from PATH (Debian: `apt-get install llvm`, which on
# bookworm is LLVM 14), or else installed with `rustup component add llvm-tools`.
# The linked ELF files are left in target/mcu-size/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
TARGET=thumbv7em-none-eabihf
TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
OUT="$TARGET_DIR/mcu-size"

die() { echo "mcu_size.sh: $*" >&2; exit 1; }

command -v rustup >/dev/null 2>&1 || die "rustup is needed (for the $TARGET target and rust-lld)"
if ! rustup target list --installed | grep -qx "$TARGET"; then
    echo "==> installing the $TARGET target (rustup target add $TARGET)" >&2
    rustup target add "$TARGET"
fi
SYSROOT="$(rustc --print sysroot)"
HOST="$(rustc -vV | sed -n 's/^host: //p')"
TOOLBIN="$SYSROOT/lib/rustlib/$HOST/bin"

# rust-lld ships with every rustup toolchain; ld.lld from PATH otherwise.
if [ -x "$TOOLBIN/rust-lld" ]; then
    LLD=("$TOOLBIN/rust-lld" -flavor gnu)
elif command -v ld.lld >/dev/null 2>&1; then
    LLD=(ld.lld)
else
    die "no rust-lld in $TOOLBIN and no ld.lld on PATH"
fi

# Finds llvm-NAME: rustup's llvm-tools, then PATH, then the newest llvm-NAME-NN.
find_llvm() {
    local name="$1" p
    if [ -x "$TOOLBIN/llvm-$name" ]; then echo "$TOOLBIN/llvm-$name"; return; fi
    if command -v "llvm-$name" >/dev/null 2>&1; then command -v "llvm-$name"; return; fi
    p="$(compgen -c "llvm-$name-" 2>/dev/null | grep -E "^llvm-$name-[0-9]+$" | sort -t- -k3 -n | tail -1 || true)"
    [ -n "$p" ] && command -v "$p"
}
SIZE="$(find_llvm size || true)"
NM="$(find_llvm nm || true)"
if [ -z "$SIZE" ] || [ -z "$NM" ]; then
    echo "==> llvm-size/llvm-nm not found; installing rustup's llvm-tools component" >&2
    echo "    (alternative: apt-get install llvm)" >&2
    rustup component add llvm-tools || die "could not install llvm-tools; install LLVM's binutils with 'rustup component add llvm-tools' or 'apt-get install llvm'"
    SIZE="$(find_llvm size || true)"
    NM="$(find_llvm nm || true)"
    [ -n "$SIZE" ] && [ -n "$NM" ] || die "llvm-size/llvm-nm still missing after installing llvm-tools"
fi

cargo build --release --quiet -p mechanoreception-mcu --target "$TARGET"
LIB="$TARGET_DIR/$TARGET/release/libmechanoreception_mcu.a"
mkdir -p "$OUT"

# Links LIB keeping only the given symbols (the first is the ELF entry) and
# everything reachable from them; writes $OUT/NAME.elf.
link() {
    local name="$1"; shift
    local args=(--gc-sections -e "$1")
    local s
    for s in "$@"; do args+=(--undefined="$s"); done
    "${LLD[@]}" "${args[@]}" -o "$OUT/$name.elf" "$LIB"
    # --undefined keeps a symbol alive but does not fail if no member defines it.
    for s in "$@"; do
        "$NM" --defined-only "$OUT/$name.elf" | awk '{print $3}' | grep -qx "$s" ||
            die "$s is not defined by $LIB"
    done
}
section() { "$SIZE" -A "$1" | awk -v s="$2" '$1 == s {print $2; f=1} END {if (!f) print 0}'; }
# "address size type name" in decimal, names demangled the same way whatever
# the llvm-nm version (LLVM 14 leaves Rust's $LT$, $GT$, .. escapes in).
symbols() {
    "$NM" -S -C --radix=d --defined-only "$1" |
        sed -E 's/\$LT\$/</g; s/\$GT\$/>/g; s/\$u20\$/ /g; s/\$u27\$/'"'"'/g; s/\.\./::/g; s/ _</ </; s/::h[0-9a-f]{16}( \(\.llvm\.[0-9]+\))?$//'
}
# Byte size of one function symbol (demangled name without its hash suffix).
symbol() {
    symbols "$1" |
        awk -v s="$2" '$3 ~ /^[tTwW]$/ { n=$4; for (i=5; i<=NF; i++) n=n" "$i; if (n == s) { print $2 + 0; exit } }'
}
# .text bytes by origin: the estimator and C shims, libm, compiler_builtins
# (soft-float and memory helpers), the rest (core, nalgebra's simba).
breakdown() {
    symbols "$1" | awk '
        $3 ~ /^[tTwW]$/ {
            n=$4; b=$2 + 0
            if (n ~ /^(estimator|mechanoreception_mcu)::/ || n ~ /^mech_/ || n ~ /<estimator::/) e+=b
            else if (n ~ /^libm::/) m+=b
            else if (n ~ /^(compiler_builtins::|__aeabi_|__)/) c+=b
            else o+=b
        }
        END { printf "estimator+API %d, libm %d, compiler_builtins %d, core and nalgebra %d\n", e, m, c, o }'
}
report() {
    local label="$1" elf="$OUT/$2.elf"
    printf '  %-44s .text %6d B  .rodata %5d B\n' "$label" "$(section "$elf" .text)" "$(section "$elf" .rodata)"
    printf '  %-44s (%s)\n' "" "$(breakdown "$elf")"
}

link f32_step mech_estimator_f32_step
link f32_firmware mech_estimator_f32_step mech_estimator_f32_init mech_params_default
link f64_step mech_estimator_step
link f64_firmware mech_estimator_step mech_estimator_init mech_params_default

echo "Flash of the estimator on $TARGET ($(date -u +%Y-%m-%d), $(rustc -V | cut -d' ' -f1-2), LLVM $(rustc -vV | sed -n 's/^LLVM version: //p'), release profile)"
echo "  linker: ${LLD[0]##*/} --gc-sections; sizes: $SIZE"
printf '  %-44s %6d B\n' "mech_estimator_f32_step (the C shim)" "$(symbol "$OUT/f32_step.elf" mech_estimator_f32_step)"
body=$(symbol "$OUT/f32_step.elf" 'estimator::estimator::Estimator<T>::step')
if [ "$body" -gt 0 ]; then
    printf '  %-44s %6d B\n' "Estimator<f32>::step (its Rust body)" "$body"
else
    printf '  %-44s %8s\n' "Estimator<f32>::step (its Rust body)" "inlined"
fi
report "f32 step and all it pulls in" f32_step
report "f32 params_default + init + step" f32_firmware
report "f64 step and all it pulls in" f64_step
report "f64 params_default + init + step" f64_firmware
