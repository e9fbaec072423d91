#!/usr/bin/env bash
# make demo: the paper's home-service example (its Sect. IV) end to end, headless:
# synthesize specs/home_service.mrs, run R1, R2 and R3 in the simulator through
# run_mission until every waste item, mail and the thief are dealt with, record a bag,
# then write the mission report. Prints where the bag and the report are.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=out/demo
bag=$out/home_service.bag
rm -f "$bag"
echo "== the paper's home-service mission: specs/home_service.mrs on maps/home,"
echo "   world and events from specs/home.scenario.yaml"
rosrun mrs_mission run_mission specs/home_service.mrs --scenario specs/home.scenario.yaml \
  --until-done --duration 600 --out "$out" --bag "$bag"
echo "== the report"
rosrun mrs_mission mission_report "$bag" -o "$out/report" >/dev/null
sed -n '/^## Events/,/^## Robots/p' "$out/report/report.md" | sed '$d'
echo "== on ground truth, at every instant (docs/missions.md: the continuous check)"
grep '^Guarantee violations' "$out/report/report.md"
echo "bag:    $bag"
echo "report: $out/report/report.md (with map.png, timeline.png and report.json beside it)"
