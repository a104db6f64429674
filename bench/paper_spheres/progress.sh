#!/usr/bin/env bash
# The loading curve and the paper's quasi-static measures so far, from a gt-triax output or
# from its checkpoint while it runs (group /series or /records/series), with h5dump only.
# Usage: progress.sh FILE [every-k-th row (default 20)]
# Prints: -eps11, q/p, phi_mob (deg, asin(3 eta / (6 + eta)) for sigma2 = sigma3), eps_v, e, Z
# (no rattlers), unbalanced ratio, kinetic/elastic, I; then the four measures over all rows
# (kinetic/frictional work per 1 % as libs/report/loading.hpp, largest kinetic energy in a
# 1 % window over the friction work done in it), p error rms/max of the rows, servo work and
# the balance error relative to the boundary work.
set -euo pipefail
f=$1; every=${2:-20}
g=/series; h5ls "$f/records/series" > /dev/null 2>&1 && g=/records/series
col() { h5dump -d "$g/$1" -y -w 0 "$f" | awk '/DATA \{/{f=1; next} f && /\}/{exit} f' | tr ',' '\n' | awk 'NF{print $1}'; }
paste <(col strain | paste - - -) <(col pressure) <(col deviator_stress) <(col void_ratio) \
      <(col coordination_no_rattlers) <(col unbalanced_force_ratio) <(col kinetic_energy | paste - -) \
      <(col elastic_energy) <(col inertial_number) <(col friction_work) <(col servo_work) \
      <(col boundary_work) <(col energy_balance_error) |
awk -v every="$every" '
  { n++; s[n]=-$1; ev[n]=$1+$2+$3; p[n]=$4; q[n]=$5; e[n]=$6; z[n]=$7; u[n]=$8; ke[n]=$9+$10; ee[n]=$11; I[n]=$12;
    fw[n]=$13; sw[n]=$14; bw[n]=$15; err[n]=$16 }
  END {
    printf "%9s %7s %6s %9s %7s %5s %7s %7s %8s\n", "-eps11", "q/p", "phi", "eps_v", "e", "Z", "unbal", "Ek/Ee", "I";
    for (k=1; k<=n; k++) if (k%every==1 || k==n) { eta=q[k]/p[k]; x=3*eta/(6+eta);
      printf "%9.5f %7.4f %6.2f %9.5f %7.4f %5.2f %7.4f %7.4f %8.2e\n", s[k], eta, atan2(x, sqrt(1-x*x))*180/3.14159265, ev[k], e[k], z[k], u[k], ke[k]/ee[k], I[k] }
    best=0; for (k=1; k<=n; k++) { eta=q[k]/p[k]; if (eta>best) { best=eta; at=s[k] } }
    x=3*best/(6+best); printf "peak q/p %.4f (phi %.2f deg) at -eps11 %.4f\n", best, atan2(x, sqrt(1-x*x))*180/3.14159265, at;
    mi=0; mk=0; su=0; sp=0; mp=0;
    for (k=1; k<=n; k++) { if (I[k]>mi) mi=I[k]; if (ee[k]>0 && ke[k]/ee[k]>mk) mk=ke[k]/ee[k]; su+=u[k];
      pe=(p[k]-1e5)/1e5; sp+=pe*pe; if (pe<0) pe=-pe; if (pe>mp) mp=pe }
    mf=0; first=1;
    for (t=1; t<=n; t++) { if (s[t] < s[1]+0.01) continue; while (s[first] < s[t]-0.01) first++;
      kmax=0; for (k=first; k<=t; k++) if (ke[k]>kmax) kmax=ke[k];
      w=fw[t]-fw[first]; if (w>0 && kmax/w>mf) mf=kmax/w }
    printf "max I %.3e (< 3e-4 %s) | max Ek/Ee %.4f (< 0.03 %s) | max Ek / friction work per 1%% %.5f (< 0.003 %s) | mean unbalanced %.4f (< 0.02 %s)\n",
      mi, mi<3e-4?"pass":"FAIL", mk, mk<0.03?"pass":"FAIL", mf, mf<0.003?"pass":"FAIL", su/n, su/n<0.02?"pass":"FAIL";
    printf "p error over the rows: rms %.4f max %.4f | servo work %.3e J = %.3f %% of boundary work %.3e J | balance error %.2e of it (%d rows)\n",
      sqrt(sp/n), mp, sw[n], 100*sw[n]/bw[n], bw[n], err[n]/bw[n], n }'
