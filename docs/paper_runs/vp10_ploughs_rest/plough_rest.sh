#!/usr/bin/env bash
# the 10 m/s plough run on the stage-3 bed, paused and analysed at 0.113, 0.5, 1.0 s, then on to 1.5 s
cd /work/main
for p in 0.113 0.5 1.0 ""; do
  echo "=== PAUSE_AT=$p $(date -u +%FT%TZ)"
  if [ -n "$p" ]; then
    BED=/work/runs/paper_loose/stage3/bed.gdck RUNS=vp10_ploughs PAUSE_AT=$p WALL_BUDGET=7000 scripts/paper/campaign.sh /work/runs/paper_campaign_s3 2 || exit 1
  else
    BED=/work/runs/paper_loose/stage3/bed.gdck RUNS=vp10_ploughs WALL_BUDGET=7000 scripts/paper/campaign.sh /work/runs/paper_campaign_s3 2 || exit 1
  fi
  [ -n "$p" ] && mkdir -p /work/runs/paper_campaign_s3/analysis_at_$p && cp -r /work/runs/paper_campaign_s3/runs/vp10_ploughs/analysis/. /work/runs/paper_campaign_s3/analysis_at_$p/
done
echo "=== done $(date -u +%FT%TZ)"
