#!/bin/sh
# Markdown rows summarising fine-tuning runs OUT/<TASK>_<INIT>_s<SEED>/metrics.csv, one row per
# (task, start): greedy win rate of the last test and mean of the last 5 tests, training
# (exploring) win rate over the whole run, last greedy test return (mean ± std over seeds), and
# the selected skill of each seed ("-" without selection).
#   finetune_summary.sh OUT "TASK ..." "INIT ..." "SEED ..."
set -eu
out=$1; tasks=$2; inits=$3; seeds=$4
echo "| task | start | greedy win rate, last test (mean ± std over seeds) | greedy win rate, mean of the last 5 tests | training win rate, whole run (exploring) | greedy test return, last test | selected skills |"
echo "|---|---|---|---|---|---|---|"
for name in $tasks; do
  for init in $inits; do
    for seed in $seeds; do
      awk -F, -v run="${name}_${init}_s$seed" '
        NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "test_win_rate") w = i; if ($i == "skill") k = i;
                                               if ($i == "train_win_rate") tw = i; if ($i == "test_return_mean") r = i }
                  next }
        $w != "" { n++; v[n] = $w; ret = $r; if (k && $k != "") skill = $k }
        $tw != "" { nt++; st += $tw }
        END { s = 0; m = (n < 5 ? n : 5); for (i = n - m + 1; i <= n; i++) s += v[i];
              printf "%s %s %s %s %s %s\n", run, v[n], s / m, (nt ? st / nt : 0), ret,
                     (skill == "" || skill == -1 ? "-" : skill) }' "$out/${name}_${init}_s$seed/metrics.csv"
    done | awk -v task="$name" -v init="$init" '
      function ms(a, n,   i, m, q) { m = 0; for (i = 1; i <= n; i++) m += a[i]; m /= n;
                                      q = 0; for (i = 1; i <= n; i++) q += (a[i] - m) ^ 2;
                                      return sprintf("%.3f ± %.3f", m, sqrt(q / n)) }
      { n++; f[n] = $2; l[n] = $3; t[n] = $4; r[n] = $5; sk = sk (n > 1 ? ", " : "") $6 }
      END { printf "| %s | %s | %s | %s | %s | %s | %s |\n", task, init, ms(f, n), ms(l, n), ms(t, n), ms(r, n), sk }'
  done
done
