#!/usr/bin/env bash
# The main job: simulate the paper's four scenarios with the truth plant (road mode "consistent"),
# replay each CAN log through the host ECU (mu_ecu --replay, the same firmware application as on the
# target), replay it through the non-normalised baseline for comparison, score both against the truth
# and draw the plots. Installs missing Debian packages first.
#   MU_DEMO_OUT=DIR        where logs, tables and plots go (default build/demo)
#   MU_ROAD_MODES="M ..."  consistent (default), lmu_scaled, kiencke
#   MU_SCENARIOS=all       every scenario of host_sim/scenario/library (default: the paper's four)
#   MU_CARS="C ..."        c_class (default), rwd_saloon, suv (host_sim/plant/include/plant/cars.hpp); each
#                          car's ECU runs with its calibration firmware/calibration/<car>.json (the C-class:
#                          c_class_default.json), and its rows carry the car after the scenario name
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${MU_JOBS:-$(nproc)}
out=${MU_DEMO_OUT:-build/demo}
read -r -a modes <<<"${MU_ROAD_MODES:-consistent}"
read -r -a cars <<<"${MU_CARS:-c_class}"
if [[ "${MU_SCENARIOS:-paper}" == all ]]; then
  scenarios=()
  for file in host_sim/scenario/library/*.json; do scenarios+=("$(basename "$file" .json)"); done
else
  scenarios=(paper_straight_braking paper_circle_braking paper_straight_35kph paper_half_circle_33m)
fi

bash toolchain/install-deps.sh host
echo "=== building the host tools (preset host) ==="
cmake --preset host >/dev/null
cmake --build --preset host -j "$jobs" --target mu_sim mu_ecu mu_baseline mu_eval mu_decode
bin=build/host
mkdir -p "$out/logs"

eval_args=()
for car in "${cars[@]}"; do
# mu_sim's file stem: the car joins the scenario's name unless it is the default C-class.
if [[ "$car" == c_class ]]; then car_part="" calib=firmware/calibration/c_class_default.json
else car_part="_$car" calib="firmware/calibration/$car.json"; fi
for mode in "${modes[@]}"; do
for scenario in "${scenarios[@]}"; do
  stem="${scenario}${car_part}_${mode}"
  echo "=== $scenario ($mode, $car): simulate, replay through mu_ecu and the baseline ==="
  "$bin/host_sim/tools/mu_sim" "host_sim/scenario/library/$scenario.json" --road-mode "$mode" --car "$car" \
    --out-dir "$out/logs"
  "$bin/firmware/host/mu_ecu" --replay "$out/logs/$stem.log" --calib "$calib" --out "$out/logs/${stem}_ecu.log" --quiet
  "$bin/host_sim/baseline/mu_baseline" "$out/logs/$stem.log" --calibration "$calib" \
    --out "$out/logs/${stem}_baseline.log" --estimator baseline
  eval_args+=(--truth "$out/logs/${stem}_truth.csv" --log "$out/logs/${stem}_ecu.log" --estimator ecu
              --truth "$out/logs/${stem}_truth.csv" --log "$out/logs/${stem}_baseline.log" --estimator baseline)
done
done
done

echo "=== results (mu_eval) ==="
"$bin/host_sim/eval_tools/mu_eval" --out-dir "$out" "${eval_args[@]}"
# The README's results table: the ECU's rows only, by car.
python3 host_sim/eval_tools/ecu_results_table.py "$out/results.csv" --cars "${cars[@]}" >"$out/results_ecu.md"
echo "tables: $out/results.md, $out/results.csv, the README's table $out/results_ecu.md; plots: $out/plots/"
