#!/bin/sh
# plot_injection.sh KBC SOURCE_DIR WORK_DIR HAVE_MUJOCO: text that reaches the gnuplot script of `kbc run --out`
# (the scenario's name, the plant's axis names, the output directory's path) never runs a command. Every
# payload would create $work/pwned if gnuplot, or a shell, executed any part of it; kbc runs with the real
# gnuplot, and the figures must still be drawn (with the payload as their text).
kbc=$1 source=$2 work=$3 have_mujoco=$4
rm -rf "$work" && mkdir -p "$work" || exit 1
marker="$work/pwned"
fail() { echo "FAIL: $*"; exit 1; }

# The check can see a command run: a script that does run one leaves the marker.
printf 'system "touch %s.control"\n' "$marker" >"$work/control.gp"
gnuplot "$work/control.gp" && test -e "$marker.control" || fail "gnuplot's system does not leave the marker"

# The payloads, one a line, written with the escapes \n, \r and \\ (printf %b); MARK is the marker's path.
cat >"$work/payloads" <<'EOF'
x\nsystem "touch MARK"\n
x\rsystem "touch MARK"\r
`touch MARK`
x' . system('touch MARK') . '
x" . system("touch MARK") . "
x'; system 'touch MARK'; print '
x"; system "touch MARK"; print "
system("touch MARK")
x\\\nsystem "touch MARK"
x\\'; system 'touch MARK' #
x\\" . system("touch MARK") . "
$(touch MARK); touch MARK @x
EOF
sed "s|MARK|$marker|g" "$work/payloads" >"$work/payloads.marked"

run_kbc() {  # run_kbc WHAT SHOWN OUT ARGS...: kbc run --out OUT ARGS exits 0, runs nothing, draws the figures
  what=$1 shown=$2 out=$3; shift 3
  "$kbc" run "$@" --out "$out" >/dev/null 2>"$work/err" || { cat "$work/err"; fail "$what: kbc run failed"; }
  test -e "$marker" && fail "$what: a command ran"
  grep -q "kbc: warning" "$work/err" && { cat "$work/err"; fail "$what: a warning about the plots"; }
  test "$(ls "$out" | grep -c '\.svg$')" -ge 1 || fail "$what: no figure in $out"
  [ "$shown" = no ] || grep -q "touch" "$out"/*.svg || fail "$what: the figure does not show the payload as text"
}

sine="$source/scenarios/paper_linear_sine.yaml"
n=0
while IFS= read -r payload; do
  n=$((n + 1))
  # The scenario's name (YAML double-quoted: the same escapes, and \" for a quote).
  yaml=$(printf '%s' "$payload" | sed 's/"/\\"/g')
  run_kbc "name $n" yes "$work/name$n" "$sine" --steps 40 --set "name=\"$yaml\""
  grep -q "^# Figures of scenario '" "$work/name$n/plot.gp" || fail "name $n: not quoted in plot.gp"
  # The output directory's path.
  dir="$work/dir$n-$(printf '%b' "$payload")"
  run_kbc "directory $n" no "$dir" "$sine" --steps 40
done <"$work/payloads.marked"
test "$n" -eq 12 || fail "read $n payloads"

# The axis names: MuJoCo joint names (XML-escaped in the model), two payloads per model.
if [ "$have_mujoco" = ON ]; then
  xml() { printf '%b' "$1" | awk 'BEGIN { RS = "\001" } {
    gsub(/&/, "\\&amp;"); gsub(/</, "\\&lt;"); gsub(/"/, "\\&quot;"); gsub(/\047/, "\\&apos;")
    gsub(/\n/, "\\&#10;"); gsub(/\r/, "\\&#13;"); printf "%s", $0 }'; }
  m=0
  while IFS= read -r first && IFS= read -r second; do
    m=$((m + 1))
    j1=$(xml "$first") j2=$(xml "$second")
    cat >"$work/arm$m.xml" <<EOF
<mujoco model="two_link_planar_arm">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 -9.81 0"><flag contact="disable"/></option>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="$j1" type="hinge" axis="0 0 1" damping="0" armature="0"/>
      <inertial pos="0.5 0 0" mass="20" diaginertia="0.8 0.8 0.8"/>
      <geom type="capsule" fromto="0 0 0 1 0 0" size="0.03" contype="0" conaffinity="0"/>
      <body name="link2" pos="1 0 0">
        <joint name="$j2" type="hinge" axis="0 0 1" damping="0" armature="0"/>
        <inertial pos="0.5 0 0" mass="10" diaginertia="0.2 0.2 0.2"/>
        <geom type="capsule" fromto="0 0 0 1 0 0" size="0.03" contype="0" conaffinity="0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="tau1" joint="$j1" gear="1"/>
    <motor name="tau2" joint="$j2" gear="1"/>
  </actuator>
</mujoco>
EOF
    cat >"$work/arm$m.yaml" <<EOF
name: arm$m
steps: 40
sample_time: 0.01
plant: {type: mujoco, model: arm$m.xml}
servo:
  type: computed_torque
  kp: 986.96
  kd: 62.83
  model:
    links:
      - {length: 1.0, com: 0.5, mass: 20, inertia: 0.8}
      - {length: 1.0, com: 0.5, mass: 10, inertia: 0.2}
    gravity: 9.81
trajectory: {type: sine, amplitude: 0.5, period: 2}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: $source/rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
EOF
    run_kbc "axes $m" yes "$work/arm$m" "$work/arm$m.yaml"
    test "$(ls "$work/arm$m" | grep -c '\.svg$')" -eq 2 || fail "axes $m: not two figures"
  done <"$work/payloads.marked"
  test "$m" -eq 6 || fail "read $m payload pairs"
fi
echo "ok: $n payloads in the name and the directory, none ran${have_mujoco:+ (MuJoCo axis names: $have_mujoco)}"
