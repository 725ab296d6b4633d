#!/bin/sh
# Markdown rows, one per fine-tuning run OUT/<NAME>/metrics.csv: the selected skill; the first
# step where the greedy win rate averaged over 4 consecutive tests reaches 0.5 (one good test is
# often a fluke); the last test's win rate and the mean of the last 5; and over the last LAST
# steps (default 300000) the win rate of the exploring training episodes (wins / episodes) and
# their mean length (steps / episodes between the first and last row of that span).
#   finetune_runs_table.sh OUT "NAME ..." [LAST]
set -eu
out=$1; names=$2; last=${3:-300000}
echo "| run | selected skill | first step with a greedy win rate >= 0.5 over 4 consecutive tests | greedy win rate, last test | greedy win rate, mean of the last 5 tests | training win rate, last $last steps | mean training episode length, last $last steps |"
echo "|---|---|---|---|---|---|---|"
for name in $names; do
  awk -F, -v run="$name" -v last="$last" '
    NR == 1 { for (i = 1; i <= NF; i++) { c[$i] = i } next }
    { n++; step[n] = $c["step"]; ep[n] = $c["episode"]; tw[n] = $c["train_win_rate"]; te[n] = $c["test_win_rate"]
      if ($c["skill"] != "") skill = $c["skill"] }
    END {
      first = "never"; nt = 0
      for (i = 1; i <= n; i++) if (te[i] != "") {
        nt++; w[nt] = te[i]
        if (first == "never" && nt >= 4 && (w[nt] + w[nt - 1] + w[nt - 2] + w[nt - 3]) / 4 >= 0.5) first = step[i]
      }
      m = (nt < 5 ? nt : 5); s = 0; for (i = nt - m + 1; i <= nt; i++) s += w[i]
      t0 = step[n] - last; j = n; while (j > 1 && step[j - 1] >= t0) j--
      sw = 0; sn = 0; for (i = j + 1; i <= n; i++) if (tw[i] != "") { sw += tw[i] * (ep[i] - ep[i - 1]); sn += ep[i] - ep[i - 1] }
      len = (ep[n] > ep[j]) ? (step[n] - step[j]) / (ep[n] - ep[j]) : 0
      printf "| %s | %s | %s | %.3f | %.3f | %.3f | %.1f |\n", run, (skill == "" || skill == -1 ? "-" : skill), first,
             w[nt], s / m, (sn ? sw / sn : 0), len }' "$out/$name/metrics.csv"
done
