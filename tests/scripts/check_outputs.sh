#!/bin/sh
# Writes every output of `dobtc check` (text table, --json -, --json FILE, --markdown) into
# OUTDIR for every shipped problem under problems/, plus variants that reach the notes the
# shipped problems do not (non-positive gains, stated F+ of each kind, other quadratures and
# switch functions, a diverged rollout). Run it with two binaries and diff -r the two OUTDIRs:
#   tests/scripts/check_outputs.sh build-a/dobtc /tmp/a; tests/scripts/check_outputs.sh build-b/dobtc /tmp/b
#   diff -r /tmp/a /tmp/b
# Run from the repository root. Exit statuses are recorded beside the outputs.
set -u
DOBTC=$(realpath "$1")
OUT=$2
mkdir -p "$OUT/variants"
run() {  # run NAME ARGS...: stdout, stderr and exit status of one check
  name=$1; shift
  "$DOBTC" check "$@" >"$OUT/$name.txt" 2>"$OUT/$name.err"
  echo $? >"$OUT/$name.rc"
}
for p in $(find problems -name '*.toml' | sort); do
  n=$(echo "$p" | tr / _)
  run "$n" "$p"
  run "$n.json-stdout" "$p" --json -
  run "$n.json-file" "$p" --json "$OUT/$n.json"
done
run paper.markdown problems/paper/*.toml --markdown -
run robust.markdown problems/robust/*.toml --markdown -

# Variants of one channel problem (written here, not shipped).
V=$OUT/variants
base=problems/paper/roll-ramp-sat.toml
sed 's/^F = \[4.0, 6.0\]/F = [4.0, 6.0]\nFplus = [0.07692307692307693, 0.11538461538461539]/' $base >$V/fplus-pinv.toml
sed 's/^F = \[4.0, 6.0\]/F = [4.0, 6.0]\nFplus = [0.08, 0.12]/' $base >$V/fplus-not.toml
sed 's/^F = \[4.0, 6.0\]/F = [4.0, 6.0]\nFplus = [0.25, 0.0]/' $base >$V/fplus-left.toml
sed 's/^F = \[4.0, 6.0\]/F = [4.0, 6.0]\nFplus = [1.6, 0.8]/' $base >$V/fplus-printed.toml
sed 's/^F = \[4.0, 6.0\]/F = [4.5, 6.0]/' $base >$V/F-nonintegral.toml
sed 's/"simpson"/"simpson-window"\nwindow = 100/' $base >$V/simpson-window.toml
sed 's/"simpson"/"trapezoid"/' $base >$V/trapezoid.toml
sed 's/"simpson"/"euler"/' $base >$V/euler.toml
sed 's/"sat"/"tanh"/' $base >$V/tanh.toml
sed 's/^L = 250.0/L = -3.0/; s/^delta2 = 0.1/delta2 = 0.0/' $base >$V/nonpositive.toml
sed 's/^K = 25.0/K = 1e9/' $base >$V/diverges.toml
sed 's/^Gamma = \[500.0, 10.0\]/Gamma = [1.0, 0.0]/' $base >$V/gamma-zero.toml
sed 's/^Gamma = \[500.0, 10.0\]/Gamma = [-1.0, 10.0]/' $base >$V/not-hurwitz.toml
sed 's/^Gamma = \[500.0, 10.0\]/Gamma = [0.0, 4.0]/' $base >$V/axis.toml
sed 's/^name = "roll"/name = "yaw"/' $base >$V/yaw.toml
for v in $(ls $V/*.toml | sort); do
  n=variant_$(basename "$v" .toml)
  run "$n" "$v"
  run "$n.json-stdout" "$v" --json -
done
(cd $V && "$DOBTC" check *.toml --markdown - >"$OUT/variants.markdown.txt" 2>"$OUT/variants.markdown.err"; echo $? >"$OUT/variants.markdown.rc")

# A vehicle whose roll gains make it diverge, and a test vehicle with plant draws.
cat >$V/vehicle-diverge.json <<'JSON'
{"roll": {"delta1": 50.0, "delta2": 0.1, "K": 25, "L": 250, "Gamma": [-500.0, -10.0]}}
JSON
run variant_vehicle-diverge problems/vehicle/paper-constant-sat.toml --gains $V/vehicle-diverge.json
run variant_vehicle-diverge.json-stdout problems/vehicle/paper-constant-sat.toml --gains $V/vehicle-diverge.json --json -
run variant_vehicle-small tests/support/vehicle/small.toml --json -
run variant_vehicle-robust-diverge problems/vehicle/robust-hover-turn.toml --gains $V/vehicle-diverge.json
