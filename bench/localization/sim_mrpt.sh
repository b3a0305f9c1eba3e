#!/bin/sh
# Simulated logs whose scans come from MRPT's own ray caster (amr-bench-mrpt-resimulate) on the five maps of maps/
# at 0.05 m cells, the same images read at 0.10 m cells, MRPT's uwb (0.04 m) map and its three other maps; amr-localize with its
# defaults from a start 0.2 m / 5 deg off; ATE RMSE and mean NEES (band printed); MRPT's pf-localization on the
# same rawlog and map (bench/eval/pf_localization.py: 2000 particles as bench/localization/pf_carmen.sh, started
# uniformly within +-0.3 m / +-10 deg of the truth), its ATE and per-step time.
# Usage: bench/localization/sim_mrpt.sh BUILD_DIR OUT_DIR [extra amr-localize args]
set -e
B=${1:-build}/bin
O=${2:-/tmp/amr-sim-mrpt}
shift 2 || true
R=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$O"
for m in office maze polygons u_trap narrow_passage; do
  sed 's/^resolution: .*/resolution: 0.10/; s#^image: #image: '"$R"'/maps/#' "$R/maps/$m.yaml" > "$O/${m}10.yaml"
done
# MRPT's own maps: its two simplemaps as grids (MRPT's loadFromSimpleMap, 0.05 m) and the Malaga campus gridmap.
D=/usr/share/mrpt/datasets
"$B/amr-bench-simplemap2grid" $D/localization_demo.simplemap.gz "$O/localization_demo.yaml" 0.05 > /dev/null
"$B/amr-bench-simplemap2grid" $D/malaga-cs-fac-building.simplemap.gz "$O/malaga-cs-fac-building.yaml" 0.05 > /dev/null
for M in "$R/maps/office.yaml" "$R/maps/maze.yaml" "$R/maps/polygons.yaml" "$O/office10.yaml" "$O/maze10.yaml" \
         "$O/polygons10.yaml" "$R/maps/u_trap.yaml" "$R/maps/narrow_passage.yaml" "$O/u_trap10.yaml" \
         "$O/narrow_passage10.yaml" $D/uwb_ro-localization_demo_map.gridmap.gz "$O/localization_demo.yaml" \
         "$O/malaga-cs-fac-building.yaml" $D/2006-MalagaCampus.gridmap.gz; do
  n=$(basename "$M" | sed 's/\..*//')
  "$B/amr-simulate" laser --map "$M" -o "$O/$n.amr.rawlog" --steps 400 --seed 3 > /dev/null 2>&1
  "$B/amr-bench-mrpt-resimulate" "$O/$n.amr.rawlog" "$O/$n.amr.gt.tum" "$M" "$O/$n.rawlog" 0.01 3 > /dev/null
  "$B/amr-localize" --rawlog "$O/$n.rawlog" --map "$M" --gt "$O/$n.amr.gt.tum" -o "$O/loc_$n" --init-offset 0.2,-0.2,5 \
      --init-std 0.3,0.3,10 "$@" > /dev/null 2>&1 || true
  python3 "$R/bench/eval/pf_localization.py" "$O/$n.rawlog" "$M" "$O/$n.amr.gt.tum" "$O/pf_$n" "$B" 2000 > /dev/null 2>&1 || true
  python3 -c "
import json; m = json.load(open('$O/loc_$n/run.json'))['metrics']
try: p = json.load(open('$O/pf_$n/metrics.json'))
except Exception: p = {'ate_rmse_m': float('nan'), 'step_ms_mean': float('nan')}
print('%-28s ATE %.4f m  NEES %.2f (band %.2f..%.2f)  %.3f ms/step  recoveries %d | pf-localization ATE %.4f m  %.2f ms/step' % ('$n', m['ate_rmse_m'], m['nees_mean'], m['nees_band95'][0], m['nees_band95'][1], m['step_ms_mean'], m['recoveries_scan'], p['ate_rmse_m'], p['step_ms_mean']))"
done
