#!/bin/sh
# A Markdown table of learning curves, one row per fine-tuning run OUT/<NAME>/metrics.csv: the
# greedy win rate averaged over the tests in the WINDOW steps (default 100000) ending at each
# mark ("-" where the run has no test there).
#   finetune_win_marks.sh OUT "NAME ..." "MARK ..." [WINDOW]
set -eu
out=$1; names=$2; marks=$3; window=${4:-100000}
printf '| run |'; for m in $marks; do printf ' %s |' "$m"; done; echo
printf '|---|'; for m in $marks; do printf -- '---|'; done; echo
for name in $names; do
  awk -F, -v run="$name" -v marks="$marks" -v window="$window" '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["test_win_rate"] != "" { n++; s[n] = $c["step"]; w[n] = $c["test_win_rate"] }
    END {
      k = split(marks, m, " "); line = "| " run " |"
      for (j = 1; j <= k; j++) {
        sum = 0; cnt = 0
        # a test lands a few steps after its interval boundary: allow 1000 steps of slack
        for (i = 1; i <= n; i++) if (s[i] > m[j] - window + 1000 && s[i] <= m[j] + 1000) { sum += w[i]; cnt++ }
        line = line (cnt ? sprintf(" %.2f |", sum / cnt) : " - |")
      }
      print line }' "$out/$name/metrics.csv"
done
