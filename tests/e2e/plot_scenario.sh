#!/usr/bin/env bash
# The plots of a scenario run by scenario_collision.sh (the paper's Fig.
# 8-9), written beside its logs with gnuplot (plot_scenario.gp):
#   OUT/distances.svg       the model's closest capsule pair (m) and joint-space
#                           pair (rad) over time, safety off and on
#   OUT/safety_torques.svg  the safety torque (N·m) of every joint where it is
#                           not zero, safety on
#   OUT/feet.svg            reference and actual foot paths (x-z, y-z, x-y; m),
#                           safety off and on
# and the foot positions they plot, from `hycol fk --trajectory`:
# OUT/feet_ref.csv (of pilot.csv's q_ref_<joint>, the same in both runs) and
# OUT/safety-*/feet.csv (of joints.csv).
#
#   plot_scenario.sh HYCOL ROBOT_YAML SCENARIO OUT_DIR
#
# The feet: the robot's links named *FOOT* whose reference moves by more than
# 1 cm (FEET="A B" names them instead). Fails loudly (non-zero, one line
# naming what) when a tool fails or a plot is not a complete SVG with its
# legend.
set -euo pipefail
hycol=$1 robot=$2 scenario=$3 out=$4
fail() { echo "FAIL: plots: $*" >&2; exit 1; }
command -v gnuplot > /dev/null || fail "no gnuplot (Debian gnuplot-nox; ./run setup installs it)"
for safety in off on; do
  for f in softboard.csv joints.csv pilot.csv; do
    [[ -s "$out/safety-$safety/$f" ]] || fail "$out/safety-$safety/$f is missing or empty"
  done
done

# The feet: the robot's *FOOT* links (the links section of `hycol inspect`)
# whose reference moves; the reference is the same in both runs (the
# pilot's, on the simulated clock).
if [[ -n "${FEET:-}" ]]; then
  candidates=$FEET
else
  candidates=$("$hycol" inspect "$robot" | awk '/^links$/ { on = 1; next } /^[^ ]/ { on = 0 } on && $1 ~ /FOOT/ { print $1 }')
  [[ -n "$candidates" ]] || fail "$robot has no link named *FOOT* (set FEET)"
fi
args=()
for f in $candidates; do args+=(--frame "$f"); done
"$hycol" fk "$robot" --trajectory "$out/safety-on/pilot.csv" --columns q_ref_ "${args[@]}" -o "$out/feet_ref.csv"
feet=$candidates
if [[ -z "${FEET:-}" ]]; then
  feet=$(awk -F, 'NR == 1 { for (i = 2; i <= NF; ++i) name[i] = $i; next }
    { for (i = 2; i <= NF; ++i) { if (NR == 2 || $i < lo[i]) lo[i] = $i; if (NR == 2 || $i > hi[i]) hi[i] = $i } }
    END { for (i = 2; i <= NF; i += 3) { m = 0; for (k = i; k < i + 3; ++k) if (hi[k] - lo[k] > m) m = hi[k] - lo[k];
          if (m > 0.01) { f = name[i]; sub(/_x$/, "", f); printf "%s%s", sep, f; sep = " " } } }' "$out/feet_ref.csv")
  [[ -n "$feet" ]] || fail "no foot of $robot moves by more than 1 cm in $scenario (set FEET)"
fi
args=()
for f in $feet; do args+=(--frame "$f"); done
for safety in off on; do
  "$hycol" fk "$robot" --trajectory "$out/safety-$safety/joints.csv" "${args[@]}" -o "$out/safety-$safety/feet.csv"
done
# What gnuplot plots, with the columns by number (plot_scenario.gp: no
# expression per point). The feet views' centre and side: the feet's extent
# over the three files, one scale on every axis; each foot's x column in
# feet_ref.csv.
feet_view=$(awk -F, -v feet="$feet" '
  FNR == 1 { delete use
             for (i = 2; i <= NF; ++i) { f = $i; sub(/_[xyz]$/, "", f)
               if (index(" " feet " ", " " f " ") > 0) { use[i] = substr($i, length($i)); if (FILENAME ~ /feet_ref.csv$/ && use[i] == "x") x[f] = i } }
             next }
  { for (i in use) { a = use[i]; if (!(a in lo) || $i < lo[a]) lo[a] = $i; if (!(a in hi) || $i > hi[a]) hi[a] = $i } }
  END { s = 0; for (a in lo) if (hi[a] - lo[a] > s) s = hi[a] - lo[a]
        n = split(feet, part, " "); for (k = 1; k <= n; ++k) { if (!(part[k] in x)) exit 1; r = r (k > 1 ? " " : "") x[part[k]] }
        printf "x_mid=%.6f; y_mid=%.6f; z_mid=%.6f; span=%.6f; ref=\047%s\047", (lo["x"] + hi["x"]) / 2, (lo["y"] + hi["y"]) / 2,
               (lo["z"] + hi["z"]) / 2, 1.1 * s, r }' \
  "$out/feet_ref.csv" "$out/safety-off/feet.csv" "$out/safety-on/feet.csv") || fail "$out/feet_ref.csv: not every foot of '$feet'"
# softboard.csv: the closest pairs' columns, the last time, the joints whose
# safety torque is not zero (safety on) and their columns.
IFS= read -r header < "$out/safety-on/softboard.csv"
IFS= read -r header_off < "$out/safety-off/softboard.csv"
[[ "$header_off" == "$header" ]] || fail "the runs' softboard.csv headers differ"
board=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) { c[$i] = i; if ($i ~ /^tau_safety_/) name[i] = substr($i, 12) } next }
  { for (i in name) if ($i + 0 != 0) used[i] = 1; t = $1 }
  END { if (!("capsule_min_m" in c) || !("joint_space_min_rad" in c)) exit 1
        for (i = 1; i <= NF; ++i) if (i in used) { n = n s name[i]; k = k s i; s = " " }
        printf "t_end_us=%s; cap=%d; js=%d; joints=\047%s\047; tau=\047%s\047", t, c["capsule_min_m"], c["joint_space_min_rad"], n, k }' \
  "$out/safety-on/softboard.csv") || fail "$out/safety-on/softboard.csv: no capsule_min_m or joint_space_min_rad column"
joints=$(sed -n "s/.*joints='\([^']*\)'.*/\1/p" <<< "$board")
[[ -n "$joints" ]] || fail "the safety torque is zero throughout the safety-on run ($out/safety-on/softboard.csv)"

model=""
while IFS= read -r line; do [[ $line =~ ^name:\ *([^ #]+) ]] && { model=${BASH_REMATCH[1]}; break; }; done < "$robot"
name="${model:-$(basename "$(dirname "$robot")")}, $(basename "$scenario" .yaml)"
gnuplot -e "dir='$out'; name='$name'; feet='$feet'; $feet_view; $board" "$(dirname "${BASH_SOURCE[0]}")/plot_scenario.gp" \
  > "$out/plots.log" 2>&1 || fail "gnuplot: $(grep -m1 -v '^$' "$out/plots.log" || true) (log: $out/plots.log)"

# Each plot a complete SVG with its axes and legend: FILE|TEXT|TEXT...
expect=("$out/distances.svg|closest capsule pair, safety off|closest capsule pair, safety on|closest joint-space pair, safety off|closest joint-space pair, safety on|capsule pair distance (m)|joint-space pair distance (rad)|time (s)"
        "$out/safety_torques.svg|safety torque (N·m)|time (s)|${joints// /|}"
        "$out/feet.svg|x (m)|y (m)|z (m)")
for f in $feet; do expect[2]+="|$f reference|$f safety off|$f safety on"; done
for e in "${expect[@]}"; do
  svg=${e%%|*}
  [[ -s "$svg" ]] || fail "$svg was not written"
  missing=$(awk -v want="$e" 'BEGIN { n = split(want, w, "|") } { for (k = 2; k <= n; ++k) if (index($0, w[k])) seen[k] = 1 }
    /<svg/ { begun = 1 } /<\/svg>/ { ended = 1 }
    END { if (!begun || !ended) m = "a complete SVG"; for (k = 2; k <= n; ++k) if (!(k in seen)) m = m (m == "" ? "" : "; ") "\047" w[k] "\047"
          printf "%s", m }' "$svg")
  [[ -z "$missing" ]] || fail "$svg has no $missing"
done
! grep -q -i warning "$out/plots.log" || fail "gnuplot: $(grep -m1 -i warning "$out/plots.log") (log: $out/plots.log)"
echo "plots: $out/distances.svg, $out/safety_torques.svg, $out/feet.svg (feet $feet; safety torque on $joints)"
